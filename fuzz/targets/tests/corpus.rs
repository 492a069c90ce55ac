//! Every input the fuzzer kept (`fuzz/corpus/<target>/`) run again through its target: what
//! once found a new path must still be handled, and quickly.

use std::time::{Duration, Instant};

#[test]
fn every_kept_input_is_handled_without_panic_or_delay() {
    let corpus = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../corpus");
    for (name, target) in fuzz_targets::TARGETS {
        let dir = corpus.join(name);
        let inputs: Vec<_> = std::fs::read_dir(&dir)
            .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
            .map(|e| e.unwrap().path())
            .collect();
        assert!(!inputs.is_empty(), "{} is empty", dir.display());
        for path in inputs {
            let data = std::fs::read(&path).unwrap();
            let start = Instant::now();
            target(&data);
            assert!(start.elapsed() < Duration::from_secs(1), "{} took {:?}", path.display(), start.elapsed());
        }
    }
}
