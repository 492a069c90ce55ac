//! Monte Carlo campaigns that give the same numbers, bit for bit, whatever the thread count,
//! the order of completion or the number of interruptions.
//!
//! - Run i's seed is a hash of the campaign seed and i, never a shared generator's next draw.
//! - Each finished run is appended to the results file (JSON lines, flushed per run), so an
//!   interrupted campaign resumes where it stopped and a finished run is never recomputed; the
//!   file's first line describes the campaign, and a file of another campaign is refused.
//! - Workers each own their simulator (FMU instances are reused with fmi2Reset) and pull run
//!   indices from a shared counter; results are reported in run order.

use anyhow::{bail, Context, Result};
use indicatif::{ProgressBar, ProgressStyle};
use serde::{de::DeserializeOwned, Deserialize, Serialize};
use statrs::distribution::{Beta, ContinuousCDF};
use std::collections::BTreeMap;
use std::io::{BufRead, Write};
use std::path::Path;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::mpsc;

/// One kind of Monte Carlo run.
pub trait Experiment: Sync {
    /// What a worker keeps between runs (a loaded system, buffers).
    type Worker;
    type Record: Serialize + DeserializeOwned + Send;

    /// Everything that defines the campaign's results; a results file with another description
    /// belongs to another campaign.
    fn describe(&self) -> serde_json::Value;
    fn worker(&self) -> Result<Self::Worker>;
    fn run(&self, worker: &mut Self::Worker, seed: u64) -> Result<Self::Record>;
}

/// Seed of run `index`: SplitMix64 of the campaign seed and the index.
pub fn run_seed(campaign_seed: u64, index: u64) -> u64 {
    let mut z = campaign_seed ^ index.wrapping_mul(0x9E37_79B9_7F4A_7C15).wrapping_add(0xD1B5_4A32_D192_ED03);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

#[derive(Serialize, Deserialize)]
struct Header {
    campaign: serde_json::Value,
    seed: u64,
}

#[derive(Serialize, Deserialize)]
struct Line<R> {
    run: u64,
    seed: u64,
    record: R,
}

/// Runs (or completes) a campaign of `runs` runs and returns every record in run order.
pub fn execute<E: Experiment>(e: &E, runs: u64, seed: u64, results: &Path, threads: usize) -> Result<Vec<E::Record>> {
    let header = Header { campaign: e.describe(), seed };
    let mut done: BTreeMap<u64, E::Record> = BTreeMap::new();
    if results.exists() {
        let file = std::fs::File::open(results).with_context(|| format!("cannot read {}", results.display()))?;
        let mut lines = std::io::BufReader::new(file).lines();
        let first = lines.next().transpose()?.unwrap_or_default();
        let found: Header = serde_json::from_str(&first)
            .with_context(|| format!("{}: first line is not a campaign description", results.display()))?;
        if found.campaign != header.campaign || found.seed != seed {
            bail!(
                "{} holds the results of another campaign ({} with seed {}); use another file",
                results.display(),
                found.campaign,
                found.seed
            );
        }
        let mut damaged = false;
        for (n, line) in lines.enumerate() {
            let line = line?;
            // A run cut off mid-write leaves a partial last line: it is simply run again.
            match serde_json::from_str::<Line<E::Record>>(&line) {
                Ok(l) => {
                    done.insert(l.run, l.record);
                }
                Err(_) if line.trim().is_empty() => {}
                Err(err) => {
                    eprintln!("{}: line {} dropped, its run is repeated: {err}", results.display(), n + 2);
                    damaged = true;
                }
            }
        }
        if damaged {
            // Rewrite the file with the intact lines only, through a temporary file so that a
            // crash now loses nothing either.
            let tmp = results.with_extension("rewrite");
            let mut text = serde_json::to_string(&header)? + "\n";
            for (run, record) in &done {
                text += &(serde_json::to_string(&Line { run: *run, seed: run_seed(seed, *run), record })? + "\n");
            }
            std::fs::write(&tmp, text)?;
            std::fs::rename(&tmp, results)?;
        }
    } else {
        if let Some(dir) = results.parent() {
            std::fs::create_dir_all(dir)?;
        }
        std::fs::write(results, serde_json::to_string(&header)? + "\n")?;
    }
    let todo: Vec<u64> = (0..runs).filter(|i| !done.contains_key(i)).collect();
    if !todo.is_empty() {
        let mut out = std::fs::OpenOptions::new().append(true).open(results)?;
        let bar = ProgressBar::new(runs).with_position(runs - todo.len() as u64);
        bar.set_style(
            ProgressStyle::with_template("{bar:40} {pos}/{len} runs  {per_sec}  ETA {eta}").expect("valid template"),
        );
        let next = AtomicUsize::new(0);
        let stop = AtomicBool::new(false);
        let (tx, rx) = mpsc::channel::<Result<(u64, u64, E::Record)>>();
        std::thread::scope(|scope| -> Result<()> {
            for _ in 0..threads.max(1) {
                let tx = tx.clone();
                let (todo, next, stop) = (&todo, &next, &stop);
                scope.spawn(move || {
                    let mut worker = match e.worker() {
                        Ok(w) => w,
                        Err(err) => {
                            let _ = tx.send(Err(err));
                            return;
                        }
                    };
                    while !stop.load(Ordering::Relaxed) {
                        let k = next.fetch_add(1, Ordering::Relaxed);
                        let Some(&index) = todo.get(k) else { break };
                        let s = run_seed(seed, index);
                        let r = e.run(&mut worker, s).with_context(|| format!("run {index} (seed {s})"));
                        if tx.send(r.map(|rec| (index, s, rec))).is_err() {
                            break;
                        }
                    }
                });
            }
            drop(tx);
            for r in rx {
                match r {
                    Ok((run, seed, record)) => {
                        let line = Line { run, seed, record };
                        writeln!(out, "{}", serde_json::to_string(&line)?)?;
                        out.flush()?;
                        done.insert(run, line.record);
                        bar.inc(1);
                    }
                    Err(err) => {
                        stop.store(true, Ordering::Relaxed);
                        return Err(err);
                    }
                }
            }
            Ok(())
        })?;
        bar.finish_and_clear();
    }
    Ok(done.into_iter().filter(|(i, _)| *i < runs).map(|(_, r)| r).collect())
}

/// A proportion with its 95 % Clopper-Pearson interval.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Proportion {
    pub successes: u64,
    pub trials: u64,
    pub value: f64,
    pub low: f64,
    pub high: f64,
}

/// k of n with the exact (Clopper-Pearson) two-sided 95 % interval.
pub fn clopper_pearson(k: u64, n: u64) -> Proportion {
    let alpha = 0.05;
    let (kf, nf) = (k as f64, n as f64);
    let low = if k == 0 { 0.0 } else { Beta::new(kf, nf - kf + 1.0).expect("valid").inverse_cdf(alpha / 2.0) };
    let high = if k == n { 1.0 } else { Beta::new(kf + 1.0, nf - kf).expect("valid").inverse_cdf(1.0 - alpha / 2.0) };
    Proportion { successes: k, trials: n, value: if n == 0 { f64::NAN } else { kf / nf }, low, high }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::atomic::AtomicU64;

    struct Dice {
        calls: AtomicU64,
        fail_at: Option<u64>,
    }

    impl Experiment for Dice {
        type Worker = ();
        type Record = u64;
        fn describe(&self) -> serde_json::Value {
            serde_json::json!({"dice": 6})
        }
        fn worker(&self) -> Result<()> {
            Ok(())
        }
        fn run(&self, _: &mut (), seed: u64) -> Result<u64> {
            let n = self.calls.fetch_add(1, Ordering::SeqCst);
            if Some(n) == self.fail_at {
                bail!("interrupted");
            }
            Ok(seed % 6)
        }
    }

    fn dice(fail_at: Option<u64>) -> Dice {
        Dice { calls: AtomicU64::new(0), fail_at }
    }

    #[test]
    fn same_numbers_for_any_thread_count() {
        let dir = tempfile::tempdir().unwrap();
        let one = execute(&dice(None), 500, 7, &dir.path().join("a.jsonl"), 1).unwrap();
        let two = execute(&dice(None), 500, 7, &dir.path().join("b.jsonl"), 2).unwrap();
        assert_eq!(one, two);
        assert_ne!(one, execute(&dice(None), 500, 8, &dir.path().join("c.jsonl"), 2).unwrap());
    }

    #[test]
    fn an_interrupted_campaign_resumes_without_recomputing() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("r.jsonl");
        assert!(execute(&dice(Some(300)), 500, 7, &path, 2).is_err());
        let resumed = dice(None);
        let r = execute(&resumed, 500, 7, &path, 2).unwrap();
        let done_before = 500 - resumed.calls.load(Ordering::SeqCst);
        assert!(done_before >= 250, "{done_before} runs were kept");
        assert_eq!(r, execute(&dice(None), 500, 7, &dir.path().join("fresh.jsonl"), 1).unwrap());
        // Asking again computes nothing.
        let again = dice(None);
        execute(&again, 500, 7, &path, 2).unwrap();
        assert_eq!(again.calls.load(Ordering::SeqCst), 0);
    }

    #[test]
    fn another_campaign_s_file_is_refused() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("r.jsonl");
        execute(&dice(None), 10, 7, &path, 1).unwrap();
        let e = execute(&dice(None), 10, 9, &path, 1).unwrap_err().to_string();
        assert!(e.contains("holds the results of another campaign"), "{e}");
    }

    #[test]
    fn clopper_pearson_matches_known_values() {
        // 5 of 100: the exact interval is [1.64 %, 11.28 %].
        let p = clopper_pearson(5, 100);
        assert!((p.low - 0.01643).abs() < 2e-5 && (p.high - 0.11284).abs() < 2e-5, "{p:?}");
        let z = clopper_pearson(0, 60_000);
        assert_eq!(z.low, 0.0);
        assert!((z.high - 6.148e-5).abs() < 1e-7, "{z:?}");
    }
}
