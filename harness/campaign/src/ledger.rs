//! A campaign's results file: its header (what the campaign is), one checked JSON line per run,
//! the lock that keeps a second writer out, and the resume that reads it back.

use crate::error::{Error, fail, io};
use crate::{Experiment, Fold, MAX_RUNS, run_seed};
use indicatif::{ProgressBar, ProgressStyle};
use serde::{Deserialize, Serialize, de::DeserializeOwned};
use std::io::Write;
use std::marker::PhantomData;
use std::os::unix::fs::{FileTypeExt, OpenOptionsExt, PermissionsExt};
use std::path::{Path, PathBuf};

/// The longest line a results file may hold: a record is a few hundred bytes.
const MAX_LINE: u64 = 1 << 20;

#[derive(Serialize, Deserialize)]
struct Header {
    campaign: serde_json::Value,
    seed: u64,
    /// Where the system was read from when the file was last opened: not part of what the
    /// campaign is (its content is, in `campaign`), but where a resume finds it by default.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    system_path: Option<PathBuf>,
}

/// The system a results file was last run with ([`Experiment::system`]), if its first line
/// names one: the default of a resume that gives none.
pub fn recorded_system(results: &Path) -> Option<PathBuf> {
    let file = open_regular(results, std::fs::OpenOptions::new().read(true), "read").ok()?;
    let mut first = String::new();
    std::io::BufRead::read_line(&mut std::io::BufReader::new(std::io::Read::take(file, MAX_LINE)), &mut first).ok()?;
    serde_json::from_str::<Header>(&first).ok()?.system_path
}

/// One finished run, as a results file holds it (one JSON line each).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Line<R> {
    /// The run's index.
    pub run: u64,
    /// Its seed, [`run_seed`] of the campaign's seed and the index.
    pub seed: u64,
    /// What it produced.
    pub record: R,
}

/// Lines as a results file holds them, one JSON object per line.
pub fn to_json_lines<R: Serialize>(lines: &[Line<R>]) -> Result<String, Error> {
    let mut text = String::new();
    for line in lines {
        text.push_str(&to_json(line).map_err(|e| Error::Results(format!("run {}: {e}", line.run)))?);
        text.push('\n');
    }
    Ok(text)
}

/// One value as a JSON text: a header or a run's line.
fn to_json<T: Serialize>(value: &T) -> Result<String, Error> {
    serde_json::to_string(value).map_err(|e| Error::Results(format!("cannot encode a line: {e}")))
}

/// A campaign's results file, open: locked for as long as the ledger lives, with which runs are
/// done and the fold of their records. Every line it takes, read back from the file or computed
/// anywhere, is checked the same way before it counts: a run of this campaign, not yet done,
/// carrying the seed the campaign derives for it, and a record its experiment's
/// [`Experiment::check`] accepts.
pub struct Ledger<R, F> {
    header: Header,
    path: PathBuf,
    out: std::fs::File,
    done: Vec<bool>,
    fold: F,
    computed: u64,
    bar: ProgressBar,
    _lock: std::fs::File,
    _record: PhantomData<R>,
}

impl<R: Serialize + DeserializeOwned, F: Fold<R>> Ledger<R, F> {
    /// Opens (or creates) `results` for a campaign of `runs` runs of `e` seeded `seed`, folding
    /// the intact records it already holds; a file of another campaign is refused.
    pub fn open<E: Experiment<Record = R>>(e: &E, runs: u64, seed: u64, results: &Path) -> Result<Self, Error> {
        if !(1..=MAX_RUNS).contains(&runs) {
            fail!(Size, "runs: {runs} is not between 1 and {MAX_RUNS}, the most runs a campaign holds");
        }
        check_results("results", results)?;
        let system_path = e.system().and_then(|p| p.canonicalize().ok());
        let header = Header { campaign: e.describe().map_err(|e| Error::Experiment(e.into()))?, seed, system_path };
        if let Some(dir) = results.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir).map_err(io(format!("cannot create {}", dir.display())))?;
        }
        let lock = lock(results)?;
        let mut fold = F::default();
        let mut done = vec![false; runs as usize];
        if results.exists() {
            read_results(e, &header, results, &mut fold, &mut done)?;
        } else {
            open_regular(results, std::fs::OpenOptions::new().write(true).create(true).truncate(true), "write")?
                .write_all((to_json(&header)? + "\n").as_bytes())
                .map_err(io(format!("cannot write {}", results.display())))?;
        }
        let out = open_regular(results, std::fs::OpenOptions::new().append(true), "append to")?;
        let finished = done.iter().filter(|d| **d).count() as u64;
        let bar = ProgressBar::new(runs).with_position(finished);
        bar.set_style(
            ProgressStyle::with_template("{bar:40} {pos}/{len} runs  {per_sec}  ETA {eta}").expect("valid template"),
        );
        Ok(Ledger {
            header,
            path: results.to_path_buf(),
            out,
            done,
            fold,
            computed: 0,
            bar,
            _lock: lock,
            _record: PhantomData,
        })
    }

    /// The runs not yet done, in ascending order.
    pub fn missing(&self) -> Vec<u64> {
        (0..self.done.len() as u64).filter(|&i| !self.done[i as usize]).collect()
    }

    /// The campaign's seed.
    pub fn seed(&self) -> u64 {
        self.header.seed
    }

    /// How many runs were added since the ledger was opened.
    pub fn computed(&self) -> u64 {
        self.computed
    }

    /// Adds finished runs: each is checked, then all are appended to the file and flushed, so
    /// an interruption loses at most the runs not yet added. A line that fails its check is an
    /// error, and nothing of the call is added.
    pub fn add<E: Experiment<Record = R>>(&mut self, e: &E, lines: &[Line<R>]) -> Result<(), Error> {
        let mut seen = std::collections::BTreeSet::new();
        for l in lines {
            match self.done.get(l.run as usize) {
                None => fail!(Results, "run {} is not a run of this campaign of {} runs", l.run, self.done.len()),
                Some(true) => fail!(Results, "run {} is done already", l.run),
                Some(false) if !seen.insert(l.run) => fail!(Results, "run {} is given twice", l.run),
                Some(false) => verify(e, self.header.seed, l).map_err(Error::Results)?,
            }
        }
        self.out
            .write_all(to_json_lines(lines)?.as_bytes())
            .and_then(|_| self.out.flush())
            .map_err(io(format!("cannot append to {}", self.path.display())))?;
        for l in lines {
            self.done[l.run as usize] = true;
            self.fold.add(l.run, &l.record);
        }
        self.computed += lines.len() as u64;
        self.bar.inc(lines.len() as u64);
        Ok(())
    }

    /// Adds runs given as a results file's lines ([`to_json_lines`]), computed elsewhere.
    pub fn add_json_lines<E: Experiment<Record = R>>(&mut self, e: &E, text: &str) -> Result<(), Error> {
        let lines = text
            .lines()
            .filter(|l| !l.trim().is_empty())
            .enumerate()
            .map(|(k, l)| {
                if l.len() as u64 > MAX_LINE {
                    fail!(Results, "line {} is longer than {MAX_LINE} bytes", k + 1);
                }
                serde_json::from_str(l).map_err(|_| Error::Results(format!("line {} is not a run's line", k + 1)))
            })
            .collect::<Result<Vec<Line<R>>, Error>>()?;
        self.add(e, &lines)
    }

    /// The fold of every record, once the runs are done; the progress bar is cleared.
    pub fn finish(self) -> Result<F, Error> {
        self.bar.finish_and_clear();
        let missing = self.done.iter().filter(|d| !**d).count() as u64;
        if missing > 0 {
            return Err(Error::Incomplete { missing, runs: self.done.len() as u64 });
        }
        Ok(self.fold)
    }
}

/// What differs between the campaign a results file holds and this one, named field by field:
/// "its system_identity is sha256:.. here sha256:..".
fn differences(found: &Header, wanted: &Header) -> String {
    let short = |v: Option<&serde_json::Value>| -> String {
        let text = v.map_or_else(|| "absent".to_string(), |v| v.to_string());
        if text.chars().count() > 80 { format!("{}...", text.chars().take(80).collect::<String>()) } else { text }
    };
    let mut out = Vec::new();
    if found.seed != wanted.seed {
        out.push(format!("its seed is {}, here {}", found.seed, wanted.seed));
    }
    match (found.campaign.as_object(), wanted.campaign.as_object()) {
        (Some(a), Some(b)) => {
            let mut keys: Vec<&String> = a.keys().chain(b.keys()).collect();
            keys.sort();
            keys.dedup();
            for k in keys.into_iter().filter(|k| a.get(*k) != b.get(*k)) {
                out.push(format!("its {k} is {}, here {}", short(a.get(k)), short(b.get(k))));
            }
        }
        _ => out.push(format!("it describes {}, here {}", short(Some(&found.campaign)), short(Some(&wanted.campaign)))),
    }
    out.join("; ")
}

/// Whether `l` is what its experiment can have produced: the seed the campaign derives for its
/// run, and a record the experiment's check accepts.
fn verify<E: Experiment>(e: &E, campaign_seed: u64, l: &Line<E::Record>) -> std::result::Result<(), String> {
    let expected = run_seed(campaign_seed, l.run);
    if l.seed != expected {
        return Err(format!("run {} carries seed {}, the campaign's seed for it is {expected}", l.run, l.seed));
    }
    e.check(l.seed, &l.record).map_err(|why| format!("run {}: {why}", l.run))
}

/// Folds the intact records of a results file for runs below `runs` into `fold`, marking them in
/// `done`; what was dropped is reported on stderr and the file rewritten without it.
fn read_results<E: Experiment, F: Fold<E::Record>>(
    e: &E,
    header: &Header,
    results: &Path,
    fold: &mut F,
    done: &mut [bool],
) -> Result<(), Error> {
    use std::io::BufRead;
    let name = results.display();
    let file = open_regular(results, std::fs::OpenOptions::new().read(true), "read")?;
    let mode = file.metadata().map_err(io(format!("cannot read {name}")))?.permissions().mode();
    let mut reader = std::io::BufReader::new(file);
    // The intact lines, kept in case the file must be rewritten without the others; named after
    // the whole name, as the lock file is (replacing the extension made `r.rewrite` its own).
    // Beside the file its links lead to, so that the rename keeps the links.
    let real = std::fs::canonicalize(results).map_err(io(format!("cannot read {name}")))?;
    let tmp = beside(&real, ".rewrite");
    let intact = open_regular(&tmp, std::fs::OpenOptions::new().write(true).create(true).truncate(true), "write")?;
    // The results file's mode, which the rename would otherwise replace with the umask's.
    intact
        .set_permissions(std::fs::Permissions::from_mode(mode & 0o777))
        .map_err(io(format!("cannot write {}", tmp.display())))?;
    let mut intact = std::io::BufWriter::new(intact);
    let mut raw = Vec::new();
    let mut read_line = |raw: &mut Vec<u8>| -> Result<bool, Error> {
        raw.clear();
        let n = std::io::Read::take(&mut reader, MAX_LINE)
            .read_until(b'\n', raw)
            .map_err(io(format!("cannot read {name}")))?;
        if raw.last() == Some(&b'\n') {
            raw.pop();
        }
        Ok(n > 0)
    };
    read_line(&mut raw)?;
    let first = std::str::from_utf8(&raw).map_err(|_| Error::Results(format!("{name}: line 1 is not UTF-8")))?;
    let found: Header = serde_json::from_str(first)
        .map_err(|_| Error::Results(format!("{name}: line 1 is not a campaign description")))?;
    if found.campaign != header.campaign || found.seed != header.seed {
        let _ = std::fs::remove_file(&tmp);
        fail!(
            Results,
            "{name} holds the results of another campaign ({}); use another file",
            differences(&found, header)
        );
    }
    let cannot_write = || io(format!("cannot write {}", tmp.display()));
    writeln!(intact, "{}", to_json(header)?).map_err(cannot_write())?;
    // Runs beyond `done` (a file of a longer campaign) are kept in the file but not folded.
    let mut beyond = std::collections::BTreeSet::new();
    let mut dropped = 0;
    let mut line_number = 1;
    while read_line(&mut raw)? {
        line_number += 1;
        if raw.iter().all(u8::is_ascii_whitespace) {
            continue;
        }
        let verdict = std::str::from_utf8(&raw)
            .map_err(|_| "not UTF-8".to_string())
            .and_then(|text| serde_json::from_str::<Line<E::Record>>(text).map_err(|err| err.to_string()))
            .and_then(|l| verify(e, header.seed, &l).map(|_| l))
            .and_then(|l| {
                let seen = done.get(l.run as usize).copied().unwrap_or_else(|| beyond.contains(&l.run));
                if seen { Err(format!("run {} is recorded twice", l.run)) } else { Ok(l) }
            });
        match verdict {
            Ok(l) => {
                match done.get_mut(l.run as usize) {
                    Some(d) => {
                        *d = true;
                        fold.add(l.run, &l.record);
                    }
                    None => {
                        beyond.insert(l.run);
                    }
                }
                intact.write_all(&raw).and_then(|_| intact.write_all(b"\n")).map_err(cannot_write())?;
            }
            Err(why) => {
                // A run cut off mid-write leaves a partial last line, reported the same way.
                eprintln!("{name}:{line_number}: dropped, its run is computed again: {why}");
                dropped += 1;
            }
        }
    }
    intact.flush().map_err(cannot_write())?;
    drop(intact);
    if dropped > 0 {
        // Replaced by the intact lines only, through the temporary file, so that a crash now
        // loses nothing either.
        std::fs::rename(&tmp, &real).map_err(io(format!("cannot replace {name}")))?;
    } else {
        let _ = std::fs::remove_file(&tmp);
    }
    Ok(())
}

/// `path` with `suffix` added to its whole name.
fn beside(path: &Path, suffix: &str) -> PathBuf {
    let mut name = path.as_os_str().to_owned();
    name.push(suffix);
    name.into()
}

/// What a file is where it is no regular file, by its metadata: a FIFO is not opened to find out,
/// since opening one waits for its other end.
fn special(path: &Path) -> Option<&'static str> {
    let t = std::fs::metadata(path).ok()?.file_type();
    Some(match () {
        _ if t.is_file() => return None,
        _ if t.is_fifo() => "a FIFO",
        _ if t.is_char_device() => "a character device",
        _ if t.is_block_device() => "a block device",
        _ if t.is_socket() => "a socket",
        _ if t.is_dir() => "a directory",
        _ => "not a file",
    })
}

/// Refuses a results file, or its lock file, that exists and is not a regular file (through its
/// symbolic links), naming `option` and the path: a campaign reads its results file back and
/// locks the other, which a FIFO would block forever and a device would not keep.
pub fn check_results(option: &str, results: &Path) -> Result<(), Error> {
    if let Some(what) = special(results) {
        fail!(Results, "{option} {}: is {what}, not a regular file; give a file", results.display());
    }
    let lock = beside(results, ".lock");
    if let Some(what) = special(&lock) {
        fail!(
            Results,
            "{option} {}: its lock file {} is {what}, not a regular file; remove it or give another results file",
            results.display(),
            lock.display()
        );
    }
    Ok(())
}

/// Opens a file of the campaign's, refusing one that is no regular file: without blocking on a
/// FIFO that appeared since [`check_results`], and checked again on what was opened.
fn open_regular(path: &Path, options: &mut std::fs::OpenOptions, doing: &str) -> Result<std::fs::File, Error> {
    let failed = || io(format!("cannot {doing} {}", path.display()));
    if let Some(what) = special(path) {
        fail!(Results, "{}: is {what}, not a regular file", path.display());
    }
    let file = options.custom_flags(libc::O_NONBLOCK).open(path).map_err(failed())?;
    if !file.metadata().map_err(failed())?.is_file() {
        fail!(Results, "{}: is not a regular file", path.display());
    }
    Ok(file)
}

/// Holds `<results>.lock` exclusively for as long as it lives.
pub(crate) fn lock(results: &Path) -> Result<std::fs::File, Error> {
    let path = beside(results, ".lock");
    let file = open_regular(
        &path,
        std::fs::OpenOptions::new().create(true).truncate(false).write(true),
        "create the lock file",
    )?;
    match file.try_lock() {
        Ok(()) => Ok(file),
        Err(std::fs::TryLockError::WouldBlock) => fail!(
            Locked,
            "{} is being written by another process (its lock file is held); wait for it or give another results file",
            results.display()
        ),
        Err(std::fs::TryLockError::Error(err)) => Err(io(format!("cannot lock {}", path.display()))(err)),
    }
}
