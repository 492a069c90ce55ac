//! Monte Carlo campaigns that give the same numbers, bit for bit, whatever the thread count,
//! the order of completion or the number of interruptions.
//!
//! - Run i's seed is a hash of the campaign seed and i, never a shared generator's next draw.
//! - Each finished run is appended to the results file (JSON lines, flushed per run), so an
//!   interrupted campaign resumes where it stopped and a finished run is never recomputed; the
//!   file's first line describes the campaign, and a file of another campaign is refused.
//! - A results file is untrusted when read back: every line must be valid UTF-8 and JSON, name
//!   a run once, carry the seed the campaign derives for that run, and pass the experiment's
//!   [`Experiment::check`]; any other line is reported with its file and line number, dropped,
//!   and its run computed again. While a campaign runs, `<results>.lock` is locked, so a second
//!   process on the same file is refused instead of interleaving lines.
//! - Workers each own their simulator (FMU instances are reused with fmi2Reset) and pull run
//!   indices from a shared counter ([`execute`]). Runs can as well be computed anywhere else, in
//!   shards of any indices ([`compute`], on another process or machine), and handed to the
//!   [`Ledger`] of the results file as lines, where they are checked like lines read back.
//! - What a campaign returns is a [`Fold`] of its records, added one at a time as they come (from
//!   the file, then from the workers): a summary that adds exactly (counts, integer sums) is the
//!   same whatever the order, and memory stays flat in the number of runs (a byte per run for
//!   which are done). A `BTreeMap<u64, Record>` keeps every record, by run.

#![forbid(unsafe_code)]
#![warn(missing_docs)]
use serde::{Serialize, de::DeserializeOwned};
use std::collections::BTreeMap;
use std::path::Path;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::mpsc;

mod error;
mod ledger;
mod proportion;
pub use error::{Error, ExperimentError};
pub use ledger::{Ledger, Line, check_results, recorded_system, to_json_lines};
pub use proportion::{Proportion, clopper_pearson, clopper_pearson_at};

/// One kind of Monte Carlo run.
pub trait Experiment: Sync {
    /// What a worker keeps between runs (a loaded system, buffers); it may serve another
    /// campaign's runs afterwards ([`complete_with`]).
    type Worker: Send;
    /// What one run produces and the results file keeps, one JSON line per run.
    type Record: Serialize + DeserializeOwned + Send;
    /// Why a run, a worker or the description failed; the campaign passes it on boxed.
    type Error: std::error::Error + Send + Sync + 'static;

    /// Everything that defines the campaign's results (for a campaign through FMUs, what
    /// identifies the system and its FMUs by content, not by name); a results file with another
    /// description belongs to another campaign.
    fn describe(&self) -> Result<serde_json::Value, Self::Error>;
    /// The system file the runs read, for a campaign through FMUs: recorded beside the
    /// description, so that a resume that names none takes it.
    fn system(&self) -> Option<&Path> {
        None
    }
    /// A fresh worker, one per thread.
    fn worker(&self) -> Result<Self::Worker, Self::Error>;
    /// The run of `seed`, which alone determines its record (whatever the thread or order).
    fn run(&self, worker: &mut Self::Worker, seed: u64) -> Result<Self::Record, Self::Error>;
    /// Whether `record` is what a run with `seed` can have produced: every field finite and in
    /// its range, and everything the seed determines (drawn positions) equal to its draw. A
    /// record read back from a results file is used only if it passes; fresh ones are checked
    /// too, so that a failing check is found at once rather than on resume.
    fn check(&self, seed: u64, record: &Self::Record) -> Result<(), String>;
}

/// What a campaign keeps of its records: a summary folded from them one at a time. The runs come
/// in any order (threads, resumes), so a fold whose result must not depend on it adds exactly.
pub trait Fold<R>: Default {
    /// Adds the record of run `run`.
    fn add(&mut self, run: u64, record: &R);
}

/// Every record, by run.
impl<R: Clone> Fold<R> for BTreeMap<u64, R> {
    fn add(&mut self, run: u64, record: &R) {
        self.insert(run, record.clone());
    }
}

/// The most runs a campaign holds: the ledger keeps a byte per run and hands out the missing
/// ones as a list, so a count beyond this is refused before anything is allocated.
pub const MAX_RUNS: u64 = 100_000_000;

/// Seed of run `index`: SplitMix64 of the campaign seed and the index.
pub fn run_seed(campaign_seed: u64, index: u64) -> u64 {
    let mut z = campaign_seed ^ index.wrapping_mul(0x9E37_79B9_7F4A_7C15).wrapping_add(0xD1B5_4A32_D192_ED03);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// Computes runs `indices` of the campaign seeded `seed` on `worker`: the lines a [`Ledger`]
/// takes, whichever process or machine computed them.
pub fn compute<E: Experiment>(
    e: &E,
    worker: &mut E::Worker,
    seed: u64,
    indices: impl IntoIterator<Item = u64>,
) -> Result<Vec<Line<E::Record>>, Error> {
    indices
        .into_iter()
        .map(|run| {
            let s = run_seed(seed, run);
            match e.run(worker, s) {
                Ok(record) => Ok(Line { run, seed: s, record }),
                Err(error) => Err(Error::Run { run, seed: s, error: error.into() }),
            }
        })
        .collect()
}

/// The most runs handed over at once.
const CHUNK: usize = 64;

/// Runs (or completes) a campaign of `runs` runs on `threads` local threads and returns the fold
/// of every record.
pub fn execute<E: Experiment, F: Fold<E::Record>>(
    e: &E,
    runs: u64,
    seed: u64,
    results: &Path,
    threads: usize,
) -> Result<F, Error> {
    let mut ledger = Ledger::<E::Record, F>::open(e, runs, seed, results)?;
    complete(e, &mut ledger, threads)?;
    ledger.finish()
}

/// Computes the runs `ledger` misses on `threads` local threads, adding them as they come.
pub fn complete<E: Experiment, F: Fold<E::Record>>(
    e: &E,
    ledger: &mut Ledger<E::Record, F>,
    threads: usize,
) -> Result<(), Error> {
    complete_with(e, ledger, threads, &mut Vec::new(), &AtomicBool::new(false))
}

/// [`complete`] with workers taken from `pool` (made where it has too few) and given back to it:
/// campaigns that differ only in what a run reads of the experiment share workers, so that a
/// loaded system is not loaded again for each. Setting `interrupt` stops the campaign after the
/// chunks under way, which are added: it then returns an error, and resumes from the file.
pub fn complete_with<E: Experiment, F: Fold<E::Record>>(
    e: &E,
    ledger: &mut Ledger<E::Record, F>,
    threads: usize,
    pool: &mut Vec<E::Worker>,
    interrupt: &AtomicBool,
) -> Result<(), Error> {
    let (missing, seed) = (ledger.missing(), ledger.seed());
    if missing.is_empty() {
        return Ok(());
    }
    let threads = threads.max(1);
    let next = AtomicUsize::new(0);
    let stop = AtomicBool::new(false);
    // Runs are claimed and handed over in chunks, so that a run of a tenth of a millisecond
    // does not wait for a hand-over and a write of its own; a chunk is written and flushed as
    // it arrives, so an interruption loses at most the chunks under way.
    let chunk = (missing.len() / (8 * threads)).clamp(1, CHUNK);
    let (tx, rx) = mpsc::channel::<Result<Vec<Line<E::Record>>, Error>>();
    let slots: Vec<Option<E::Worker>> = (0..threads).map(|_| pool.pop()).collect();
    std::thread::scope(|scope| -> Result<(), Error> {
        let handles: Vec<_> = slots
            .into_iter()
            .map(|slot| {
                let tx = tx.clone();
                let (missing, next, stop) = (&missing, &next, &stop);
                scope.spawn(move || {
                    let mut worker = match slot.map_or_else(|| e.worker(), Ok) {
                        Ok(w) => w,
                        Err(err) => {
                            let _ = tx.send(Err(Error::Experiment(err.into())));
                            return None;
                        }
                    };
                    while !stop.load(Ordering::Relaxed) && !interrupt.load(Ordering::Relaxed) {
                        let k = next.fetch_add(chunk, Ordering::Relaxed);
                        let Some(claimed) = missing.get(k..(k + chunk).min(missing.len())) else { break };
                        let finished = compute(e, &mut worker, seed, claimed.iter().copied());
                        let failed = finished.is_err();
                        if tx.send(finished).is_err() || failed {
                            return None;
                        }
                    }
                    Some(worker)
                })
            })
            .collect();
        drop(tx);
        let mut outcome = Ok(());
        for r in rx {
            if let Err(err) = r.and_then(|finished| ledger.add(e, &finished)) {
                stop.store(true, Ordering::Relaxed);
                outcome = Err(err);
                break;
            }
        }
        if outcome.is_ok() && interrupt.load(Ordering::Relaxed) {
            outcome = Err(Error::Interrupted);
        }
        // A worker whose runs failed is not given back: its state is unknown.
        for h in handles {
            match h.join() {
                Ok(Some(w)) => pool.push(w),
                Ok(None) => {}
                Err(panic) => std::panic::resume_unwind(panic),
            }
        }
        outcome
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ledger::lock;
    use std::os::unix::fs::FileTypeExt;
    use std::sync::atomic::AtomicU64;

    struct Dice {
        calls: AtomicU64,
        fail_at: Option<u64>,
    }

    impl Experiment for Dice {
        type Worker = ();
        type Record = u64;
        type Error = std::io::Error;
        fn describe(&self) -> Result<serde_json::Value, std::io::Error> {
            Ok(serde_json::json!({"dice": 6}))
        }
        fn worker(&self) -> Result<(), std::io::Error> {
            Ok(())
        }
        fn run(&self, _: &mut (), seed: u64) -> Result<u64, std::io::Error> {
            let n = self.calls.fetch_add(1, Ordering::SeqCst);
            if Some(n) == self.fail_at {
                return Err(std::io::Error::other("interrupted"));
            }
            Ok(seed % 6)
        }
        fn check(&self, seed: u64, record: &u64) -> Result<(), String> {
            (*record == seed % 6).then_some(()).ok_or_else(|| format!("{record} is not this seed's throw"))
        }
    }

    /// Every record, by run.
    fn all(e: &Dice, runs: u64, seed: u64, results: &Path, threads: usize) -> Result<BTreeMap<u64, u64>, Error> {
        execute(e, runs, seed, results, threads)
    }

    fn dice(fail_at: Option<u64>) -> Dice {
        Dice { calls: AtomicU64::new(0), fail_at }
    }

    #[test]
    fn same_numbers_for_any_thread_count() {
        let dir = tempfile::tempdir().unwrap();
        let one = all(&dice(None), 500, 7, &dir.path().join("a.jsonl"), 1).unwrap();
        let two = all(&dice(None), 500, 7, &dir.path().join("b.jsonl"), 2).unwrap();
        assert_eq!(one, two);
        assert_ne!(one, all(&dice(None), 500, 8, &dir.path().join("c.jsonl"), 2).unwrap());
    }

    #[test]
    fn an_interrupted_campaign_resumes_without_recomputing() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("r.jsonl");
        assert!(all(&dice(Some(300)), 500, 7, &path, 2).is_err());
        let resumed = dice(None);
        let r = all(&resumed, 500, 7, &path, 2).unwrap();
        let done_before = 500 - resumed.calls.load(Ordering::SeqCst);
        assert!(done_before >= 250, "{done_before} runs were kept");
        assert_eq!(r, all(&dice(None), 500, 7, &dir.path().join("fresh.jsonl"), 1).unwrap());
        // Asking again computes nothing.
        let again = dice(None);
        all(&again, 500, 7, &path, 2).unwrap();
        assert_eq!(again.calls.load(Ordering::SeqCst), 0);
    }

    #[test]
    fn another_campaign_s_file_is_refused() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("r.jsonl");
        all(&dice(None), 10, 7, &path, 1).unwrap();
        let e = all(&dice(None), 10, 9, &path, 1).unwrap_err().to_string();
        assert!(e.contains("holds the results of another campaign"), "{e}");
    }

    #[test]
    fn forged_damaged_and_duplicated_lines_are_dropped_and_recomputed() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("r.jsonl");
        let honest = all(&dice(None), 20, 7, &path, 1).unwrap();
        let good = std::fs::read_to_string(&path).unwrap();
        let lines: Vec<&str> = good.lines().collect();
        let line = |run: u64, seed: u64, record: u64| format!("{{\"run\":{run},\"seed\":{seed},\"record\":{record}}}");
        // Run 3's line replaced by a forged seed, run 5's by a wrong record, run 8's by bad
        // UTF-8; run 9 duplicated with another record; garbage and a cut-off line at the end.
        let mut text: Vec<u8> = Vec::new();
        for (k, l) in lines.iter().enumerate() {
            let run = k.saturating_sub(1) as u64;
            let replaced = match k {
                0 => l.to_string(),
                _ if run == 3 => line(3, 12345, 0),
                _ if run == 5 => line(5, run_seed(7, 5), (run_seed(7, 5) + 1) % 6),
                _ if run == 8 => String::from_utf8_lossy(b"{\"run\":8,\"seed\":1,\"record\":\xff}").into_owned(),
                _ => l.to_string(),
            };
            if k > 0 && run == 8 {
                text.extend_from_slice(b"{\"run\":8,\xff\xfe}");
            } else {
                text.extend_from_slice(replaced.as_bytes());
            }
            text.push(b'\n');
        }
        text.extend_from_slice(line(9, run_seed(7, 9), (run_seed(7, 9) + 1) % 6).as_bytes());
        text.extend_from_slice(b"\nnot json\n{\"run\":1");
        std::fs::write(&path, &text).unwrap();
        let again = dice(None);
        assert_eq!(all(&again, 20, 7, &path, 2).unwrap(), honest);
        assert_eq!(again.calls.load(Ordering::SeqCst), 3, "runs 3, 5 and 8 computed again");
        // The file was rewritten clean: nothing to drop or compute next time.
        let third = dice(None);
        assert_eq!(all(&third, 20, 7, &path, 2).unwrap(), honest);
        assert_eq!(third.calls.load(Ordering::SeqCst), 0);
    }

    /// `f`'s outcome, or `None` if it did not return within seconds: a file that blocks must
    /// fail the test, not hang it.
    fn within<T: Send + 'static>(f: impl FnOnce() -> T + Send + 'static) -> Option<T> {
        let (send, receive) = mpsc::channel();
        std::thread::spawn(move || {
            let _ = send.send(f());
        });
        receive.recv_timeout(std::time::Duration::from_secs(20)).ok()
    }

    fn mkfifo(path: &Path) {
        rustix::fs::mkfifoat(rustix::fs::CWD, path, rustix::fs::Mode::from_raw_mode(0o600)).unwrap();
    }

    #[test]
    fn a_results_or_lock_file_that_is_no_regular_file_is_refused_without_blocking() {
        let dir = tempfile::tempdir().unwrap();
        let fifo = dir.path().join("r.jsonl");
        mkfifo(&fifo);
        let named = format!("{}: is a FIFO, not a regular file", fifo.display());
        let e = check_results("--results", &fifo).unwrap_err().to_string();
        assert!(e.starts_with(&format!("--results {named}")), "{e}");
        let path = fifo.clone();
        assert_eq!(within(move || recorded_system(&path)), Some(None), "reading a FIFO's first line waits forever");
        let path = fifo.clone();
        let e = within(move || all(&dice(None), 10, 7, &path, 1).map_err(|e| e.to_string())).expect("it blocked");
        assert!(e.unwrap_err().starts_with(&format!("results {named}")));
        assert!(std::fs::symlink_metadata(&fifo).unwrap().file_type().is_fifo());

        let results = dir.path().join("s.jsonl");
        let lock = dir.path().join("s.jsonl.lock");
        mkfifo(&lock);
        let path = results.clone();
        let e = within(move || all(&dice(None), 10, 7, &path, 1).map_err(|e| e.to_string())).expect("it blocked");
        let e = e.unwrap_err();
        assert!(e.contains(&format!("its lock file {} is a FIFO", lock.display())), "{e}");
        assert!(!results.exists(), "nothing is written before the refusal");
    }

    #[test]
    fn a_rewritten_results_file_keeps_its_mode_and_may_have_any_name() {
        use std::os::unix::fs::PermissionsExt;
        let dir = tempfile::tempdir().unwrap();
        // A results file whose name is the one the rewrite's temporary file once took.
        for name in ["r.jsonl", "r.rewrite"] {
            let path = dir.path().join(name);
            let honest = all(&dice(None), 20, 7, &path, 1).unwrap();
            std::fs::set_permissions(&path, std::fs::Permissions::from_mode(0o640)).unwrap();
            let mut text = std::fs::read_to_string(&path).unwrap();
            text.push_str("not json\n");
            std::fs::write(&path, text).unwrap();
            assert_eq!(all(&dice(None), 20, 7, &path, 1).unwrap(), honest, "{name}");
            assert_eq!(std::fs::metadata(&path).unwrap().permissions().mode() & 0o777, 0o640, "{name}");
        }
    }

    #[test]
    fn a_second_writer_of_one_results_file_is_refused() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("r.jsonl");
        let held = lock(&path).unwrap();
        let e = all(&dice(None), 10, 7, &path, 1).unwrap_err().to_string();
        assert!(e.contains("is being written by another process"), "{e}");
        drop(held);
        all(&dice(None), 10, 7, &path, 1).unwrap();
    }

    #[test]
    fn shards_computed_elsewhere_give_the_campaign_s_numbers() {
        let dir = tempfile::tempdir().unwrap();
        let e = dice(None);
        let local = all(&e, 300, 7, &dir.path().join("local.jsonl"), 2).unwrap();
        let path = dir.path().join("shards.jsonl");
        let mut ledger = Ledger::<u64, BTreeMap<u64, u64>>::open(&e, 300, 7, &path).unwrap();
        let missing = ledger.missing();
        // Uneven shards, added out of order, as workers finish them.
        let shards: Vec<&[u64]> = missing.chunks(37).rev().collect();
        for shard in shards {
            let lines = compute(&e, &mut (), ledger.seed(), shard.iter().copied()).unwrap();
            ledger.add_json_lines(&e, &to_json_lines(&lines).unwrap()).unwrap();
        }
        assert_eq!(ledger.computed(), 300);
        assert_eq!(ledger.finish().unwrap(), local);
        // The file holds every run once, and resumes as any campaign's.
        let again = dice(None);
        assert_eq!(all(&again, 300, 7, &path, 1).unwrap(), local);
        assert_eq!(again.calls.load(Ordering::SeqCst), 0);
    }

    #[test]
    fn a_ledger_refuses_forged_repeated_and_foreign_runs() {
        let dir = tempfile::tempdir().unwrap();
        let e = dice(None);
        let mut ledger = Ledger::<u64, BTreeMap<u64, u64>>::open(&e, 10, 7, &dir.path().join("r.jsonl")).unwrap();
        let good = compute(&e, &mut (), 7, [2, 3]).unwrap();
        let mut forged = good.clone();
        forged[1].record = (forged[1].record + 1) % 6;
        let err = ledger.add(&e, &forged).unwrap_err().to_string();
        assert!(err.contains("run 3") && err.contains("is not this seed's throw"), "{err}");
        let mut reseeded = good.clone();
        reseeded[0].seed ^= 1;
        assert!(ledger.add(&e, &reseeded).unwrap_err().to_string().contains("carries seed"));
        let twice = [good[0].clone(), good[0].clone()];
        assert!(ledger.add(&e, &twice).unwrap_err().to_string().contains("given twice"));
        assert!(ledger.add(&e, &compute(&e, &mut (), 7, [10]).unwrap()).unwrap_err().to_string().contains("not a run"));
        assert!(ledger.add_json_lines(&e, "{\"run\":1}").unwrap_err().to_string().contains("line 1"));
        // Nothing of a refused call was added; the honest lines then are, once.
        assert_eq!(ledger.computed(), 0);
        ledger.add(&e, &good).unwrap();
        assert!(ledger.add(&e, &good[..1]).unwrap_err().to_string().contains("done already"));
        assert_eq!(ledger.missing(), vec![0, 1, 4, 5, 6, 7, 8, 9]);
        assert!(ledger.finish().unwrap_err().to_string().contains("8 of the campaign's 10 runs are not done"));
    }
}
