//! A process-wide memo of a few expensive values: the jitter generator's tables, the far field's
//! intensity profiles, a controller's loop figures. Every run of a Monte Carlo worker initializes
//! an FMU or a model again with the same parameters, so each is computed once per process; a
//! sweep over a parameter must not grow memory without bound, so the least recently used value
//! goes beyond a capacity. Declared with [`bounded_cache!`], a cache is also emptied when its
//! library is unloaded (dlclose) or the process exits, so that no value outlives the code that
//! owns it.

#![forbid(unsafe_code)]
#![warn(missing_docs)]

use std::convert::Infallible;
use std::sync::{Mutex, MutexGuard};

#[doc(hidden)]
pub use dtor as __dtor;

/// Values by key, at most `capacity` of them, the least recently used evicted first.
#[derive(Debug)]
pub struct BoundedCache<K, V> {
    // Most recently used last.
    entries: Mutex<Vec<(K, V)>>,
    capacity: usize,
}

impl<K: PartialEq, V: Clone> BoundedCache<K, V> {
    /// An empty cache that keeps at most `capacity` values (at least one).
    pub const fn new(capacity: usize) -> Self {
        BoundedCache { entries: Mutex::new(Vec::new()), capacity: if capacity == 0 { 1 } else { capacity } }
    }

    fn entries(&self) -> MutexGuard<'_, Vec<(K, V)>> {
        // A panic while the lock was held cannot leave an entry half made: entries are pushed whole.
        self.entries.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
    }

    fn take(entries: &mut Vec<(K, V)>, key: &K) -> Option<V> {
        let k = entries.iter().position(|(k, _)| k == key)?;
        let entry = entries.remove(k);
        let value = entry.1.clone();
        entries.push(entry);
        Some(value)
    }

    /// The value of `key`, made by `make` when the cache does not hold it. `make` runs outside the
    /// lock, so that other keys are not held up; when two threads make the same value at once,
    /// both get the one stored first.
    pub fn get_or_try_insert_with<E>(&self, key: K, make: impl FnOnce(&K) -> Result<V, E>) -> Result<V, E> {
        if let Some(v) = Self::take(&mut self.entries(), &key) {
            return Ok(v);
        }
        let made = make(&key)?;
        let mut entries = self.entries();
        if let Some(v) = Self::take(&mut entries, &key) {
            return Ok(v);
        }
        if entries.len() >= self.capacity {
            entries.remove(0);
        }
        entries.push((key, made.clone()));
        Ok(made)
    }

    /// [`get_or_try_insert_with`](Self::get_or_try_insert_with) for a value that cannot fail.
    pub fn get_or_insert_with(&self, key: K, make: impl FnOnce(&K) -> V) -> V {
        match self.get_or_try_insert_with(key, |k| Ok::<V, Infallible>(make(k))) {
            Ok(v) => v,
        }
    }

    /// Drops every value. At exit another thread may still hold the lock; then the operating
    /// system reclaims everything and nothing is dropped here.
    pub fn clear(&self) {
        if let Ok(mut entries) = self.entries.try_lock() {
            *entries = Vec::new();
        }
    }

    /// How many values the cache holds.
    pub fn len(&self) -> usize {
        self.entries().len()
    }

    /// Whether the cache holds no value.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// Declares a `static` [`BoundedCache`] that is emptied when the library is unloaded or the
/// process exits:
///
/// ```
/// bounded_cache::bounded_cache! {
///     /// Squares computed so far.
///     static SQUARES: BoundedCache<u64, u64> = 16;
/// }
/// assert_eq!(SQUARES.get_or_insert_with(3, |x| x * x), 9);
/// ```
#[macro_export]
macro_rules! bounded_cache {
    ($(#[$meta:meta])* $vis:vis static $name:ident: BoundedCache<$key:ty, $value:ty> = $capacity:expr;) => {
        $(#[$meta])*
        $vis static $name: $crate::BoundedCache<$key, $value> = $crate::BoundedCache::new($capacity);
        const _: () = {
            #[$crate::__dtor::dtor(unsafe, crate_path = $crate::__dtor)]
            fn clear() {
                $name.clear();
            }
        };
    };
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keeps_the_most_recently_used_and_evicts_the_least() {
        let cache = BoundedCache::new(2);
        let made = std::cell::Cell::new(0);
        let get = |k: u32| {
            cache.get_or_insert_with(k, |k| {
                made.set(made.get() + 1);
                k * 10
            })
        };
        assert_eq!(get(1), 10);
        assert_eq!(get(2), 20);
        assert_eq!(get(1), 10); // 1 is now the most recent
        assert_eq!(get(3), 30); // evicts 2
        assert_eq!(get(1), 10);
        assert_eq!(get(2), 20); // made again
        assert_eq!(made.get(), 4);
        assert_eq!(cache.len(), 2);
    }

    #[test]
    fn a_failure_is_returned_and_not_kept() {
        let cache: BoundedCache<u32, u32> = BoundedCache::new(4);
        assert_eq!(cache.get_or_try_insert_with(1, |_| Err("no")), Err("no"));
        assert!(cache.is_empty());
        assert_eq!(cache.get_or_try_insert_with(1, |_| Ok::<_, &str>(5)), Ok(5));
        cache.clear();
        assert!(cache.is_empty());
    }
}
