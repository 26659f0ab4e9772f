//! The runs of a study (`study`, `converge`, `precision PROBLEM`) as independent jobs that can be
//! split over shards, processes or MPI ranks and put back together.
//!
//! A command lists its jobs (label and [`RunSpec`]) from its flags; [`execute`] runs those of
//! one shard ([`Shard::owns`]: job i belongs to shard i mod N, since the runs' costs differ
//! widely) into a [`Part`] of the study `KEY` (`study-sod`, `converge-sod`, `precision-sod`, so
//! that several studies can share one `--out`): per job a record `runs/KEY/LABEL.json` (the
//! run's summary, its output series, its peak heap, or why it failed) and its final frame
//! `runs/KEY/LABEL.hdf5` (f64, bit for bit), and `runs/KEY/shard.json` naming the shard. [`assemble`] takes the parts of every shard, checks
//! that each job was run exactly once and with the spec the command asks for, re-validates each
//! final frame and returns the outcomes in job order. A one-process run goes through the same
//! records (in memory), so a merged study is the one-process study, wall times aside.
//!
//! On disk a part is a folder (`--out`); between MPI ranks it is the same files as one bundle
//! of bytes ([`Part::to_bytes`]).

use crate::CliError;
use crate::cmd::fuzz_state::{array, text, uint};
use gdisph_driver::run::{RunSpec, Summary};
use gdisph_snapshot::{Snapshot, WriteOptions};
use gdisph_validation::checker::{self, Options};
use gdisph_validation::shard::{Shard, check_cover};
use gdisph_validation::study::{Outcome, Sample};
use serde_json::{Value, json};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// One run of a study.
#[derive(Clone, Debug)]
pub struct Job {
    /// Its name in the study and in file names (`gdisph`, `n200`, `2d-f32`).
    pub label: String,
    /// What it runs.
    pub spec: RunSpec,
}

/// Why a job failed: the exit code its error has ([`CliError::exit_code`]) and the message.
#[derive(Clone, Debug, PartialEq)]
pub struct Failed {
    /// 1, 2 or 3.
    pub code: u8,
    /// The error's message.
    pub message: String,
}

impl Failed {
    /// The failure as the CLI error of the same class.
    pub fn into_error(self) -> CliError {
        match self.code {
            1 => CliError::CheckFailed(self.message),
            2 => CliError::Input(self.message),
            _ => CliError::Internal(self.message),
        }
    }

    /// The failure of a CLI error.
    pub fn of(e: &CliError) -> Failed {
        Failed { code: e.exit_code(), message: e.to_string() }
    }
}

/// What identifies a run: its spec without the thread count (which changes nothing in the
/// result) and the checker's options, printed round-trip exact.
fn fingerprint(spec: &RunSpec, options: &Options) -> String {
    format!("{:?} {options:?}", RunSpec { threads: None, ..*spec })
}

/// The files of one shard's runs.
#[derive(Clone, Debug, Default)]
pub struct Part {
    /// Where it came from (a folder, an MPI rank), for errors.
    pub source: String,
    /// File name (in `runs/KEY/`) → contents.
    pub files: BTreeMap<String, Vec<u8>>,
}

/// The part's index file.
const INDEX: &str = "shard.json";

impl Part {
    /// The shard named in `shard.json`, the study whose runs it holds and their labels.
    fn index(&self) -> Result<(Shard, String, Vec<String>), CliError> {
        let bad = |e: String| CliError::input(format!("{}: {INDEX}: {e}", self.source));
        let bytes = self.files.get(INDEX).ok_or_else(|| {
            CliError::input(format!("{}: no {INDEX} (not the --out of a --shard run of this command?)", self.source))
        })?;
        let v: Value = serde_json::from_slice(bytes).map_err(|e| bad(e.to_string()))?;
        let shard = Shard::parse(text(&v["shard"], "shard").map_err(bad)?).map_err(|e| bad(e.to_string()))?;
        let mut jobs = Vec::new();
        for (i, j) in array(&v["jobs"], "jobs").map_err(bad)?.iter().enumerate() {
            jobs.push(text(j, &format!("jobs[{i}]")).map_err(bad)?.to_owned());
        }
        Ok((shard, text(&v["study"], "study").map_err(bad)?.to_owned(), jobs))
    }

    /// Reads the part of study `key` a shard wrote under `dir`: `runs/KEY/*`.
    pub fn read(dir: &Path, key: &str) -> Result<Part, CliError> {
        let source = dir.display().to_string();
        let read =
            |p: &Path| std::fs::read(p).map_err(|e| CliError::input(format!("{}: cannot read: {e}", p.display())));
        let runs = dir.join("runs").join(key);
        if !runs.join(INDEX).is_file() {
            return Err(CliError::input(format!(
                "{source}: no runs/{key}/{INDEX} (not the --out of a --shard run of this command?)"
            )));
        }
        let mut files = BTreeMap::new();
        let entries =
            std::fs::read_dir(&runs).map_err(|e| CliError::input(format!("{}: cannot read: {e}", runs.display())))?;
        for entry in entries {
            let entry = entry.map_err(|e| CliError::input(format!("{}: {e}", runs.display())))?;
            let name = entry.file_name().to_string_lossy().into_owned();
            // Temporary files of an interrupted atomic write start with a dot.
            if !name.starts_with('.') && (name.ends_with(".json") || name.ends_with(".hdf5")) {
                files.insert(name, read(&entry.path())?);
            }
        }
        Ok(Part { source, files })
    }

    /// Writes the part of study `key` under `dir/runs/KEY` (created if missing), each file
    /// atomically.
    pub fn write(&self, dir: &Path, key: &str) -> Result<(), CliError> {
        let root = dir.join("runs").join(key);
        std::fs::create_dir_all(&root)
            .map_err(|e| CliError::input(format!("--out {}: cannot create the folder: {e}", root.display())))?;
        for (name, bytes) in &self.files {
            crate::cmd::riemann::write_atomically(&root.join(name), |f| Ok(f.write_all(bytes)?))?;
        }
        Ok(())
    }

    /// The part as one byte string (for an MPI gather): per file, the name's and the contents'
    /// lengths as little-endian u64 and the bytes.
    pub fn to_bytes(&self) -> Vec<u8> {
        let mut out = Vec::new();
        for (name, bytes) in &self.files {
            out.extend((name.len() as u64).to_le_bytes());
            out.extend(name.as_bytes());
            out.extend((bytes.len() as u64).to_le_bytes());
            out.extend(bytes);
        }
        out
    }

    /// The part of [`Part::to_bytes`]'s bytes.
    pub fn from_bytes(mut b: &[u8], source: String) -> Result<Part, CliError> {
        let bad = || CliError::Internal(format!("{source}: a damaged bundle of run files"));
        let take = |b: &mut &[u8]| -> Result<Vec<u8>, CliError> {
            let (len, rest) = b.split_first_chunk::<8>().ok_or_else(bad)?;
            let len = usize::try_from(u64::from_le_bytes(*len)).map_err(|_| bad())?;
            let (data, rest) = rest.split_at_checked(len).ok_or_else(bad)?;
            *b = rest;
            Ok(data.to_vec())
        };
        let mut files = BTreeMap::new();
        while !b.is_empty() {
            let name = String::from_utf8(take(&mut b)?).map_err(|_| bad())?;
            files.insert(name, take(&mut b)?);
        }
        Ok(Part { source, files })
    }
}

/// Runs the jobs of `shard` with `run_job` into a part of study `key`.
pub fn execute(
    key: &str,
    jobs: &[Job],
    shard: Shard,
    options: &Options,
    mut run_job: impl FnMut(&Job) -> Result<Outcome, Failed>,
) -> Result<Part, CliError> {
    // The global thread pool's own allocations would count in the peak heap of whichever run
    // comes first in a process; start it before any is measured, so that a run's peak does not
    // depend on which shard ran it.
    let _ = rayon::current_num_threads();
    let mut part = Part { source: "this process".into(), files: BTreeMap::new() };
    let mut owned = Vec::new();
    for (i, job) in jobs.iter().enumerate().filter(|(i, _)| shard.owns(*i)) {
        owned.push(job.label.clone());
        let mut record = json!({ "label": job.label, "job": i, "spec": fingerprint(&job.spec, options) });
        match run_job(job) {
            Ok(o) => {
                let bytes = o
                    .snapshot
                    .to_hdf5_bytes(&WriteOptions::default())
                    .map_err(|e| CliError::Internal(format!("{}: the final frame: {e}", job.label)))?;
                part.files.insert(format!("{}.hdf5", job.label), bytes);
                record["summary"] = json!({
                    "particles": o.summary.particles,
                    "wall_seconds": o.summary.wall_seconds,
                    "energy_error": o.summary.energy_error,
                    "momentum_error": o.summary.momentum_error,
                });
                record["series"] =
                    o.series.iter().map(|s| json!({ "time": s.time, "mode_amplitude": s.mode_amplitude })).collect();
                record["peak_heap_bytes"] = json!(o.peak_heap_bytes);
            }
            Err(f) => record["failed"] = json!({ "code": f.code, "message": f.message }),
        }
        let text = serde_json::to_vec_pretty(&record).map_err(CliError::input)?;
        part.files.insert(format!("{}.json", job.label), text);
    }
    let index = json!({ "study": key, "shard": shard.to_string(), "jobs": owned });
    part.files.insert(INDEX.into(), serde_json::to_vec_pretty(&index).map_err(CliError::input)?);
    Ok(part)
}

fn float(v: &Value, at: &str) -> Result<f64, String> {
    v.as_f64().ok_or_else(|| format!("{at}: missing or not a number"))
}

/// The outcome of `job` from its record and final frame, the frame validated with `options`.
fn outcome(job: &Job, record: &Value, frame: Option<&Vec<u8>>, options: &Options) -> Result<Outcome, String> {
    let s = &record["summary"];
    let summary = Summary {
        particles: uint(&s["particles"], "summary.particles")? as usize,
        // The driver's work counters are not part of any study's output.
        counters: Default::default(),
        wall_seconds: float(&s["wall_seconds"], "summary.wall_seconds")?,
        energy_error: float(&s["energy_error"], "summary.energy_error")?,
        momentum_error: float(&s["momentum_error"], "summary.momentum_error")?,
    };
    let mut series = Vec::new();
    for (i, x) in array(&record["series"], "series")?.iter().enumerate() {
        let mode_amplitude = match &x["mode_amplitude"] {
            Value::Null => None,
            m => Some(float(m, &format!("series[{i}].mode_amplitude"))?),
        };
        series.push(Sample { time: float(&x["time"], &format!("series[{i}].time"))?, mode_amplitude });
    }
    let peak_heap_bytes = record["peak_heap_bytes"].as_u64().map(|b| b as usize);
    let bytes = frame.ok_or_else(|| format!("no final frame {}.hdf5", job.label))?;
    let snapshot = Snapshot::from_bytes(bytes).map_err(|e| format!("{}.hdf5: {e}", job.label))?;
    let report = checker::validate(&snapshot, &job.spec.problem, options).map_err(|e| e.to_string())?;
    Ok(Outcome { spec: job.spec, summary, snapshot, report, series, peak_heap_bytes })
}

/// Where two fingerprints first differ: a few words of each around it (`… n: 50, t_end …
/// here, … n: 60, t_end … asked for`), so that the error says what mismatched.
fn difference(got: &str, want: &str) -> String {
    let mut at = got.bytes().zip(want.bytes()).position(|(a, b)| a != b).unwrap_or(got.len().min(want.len()));
    // (Both agree before `at`, so one char boundary serves both.)
    while !got.is_char_boundary(at) || !want.is_char_boundary(at) {
        at -= 1;
    }
    let window = |s: &str| {
        let start = s[..at.min(s.len())].rfind(['{', ',']).map_or(0, |i| i + 1);
        let end = s[at.min(s.len())..].find([',', '}']).map_or(s.len(), |i| at + i);
        s[start..end].trim().to_owned()
    };
    format!("`{}` in the run, `{}` asked for", window(got), window(want))
}

/// Every job's outcome (or why it failed), in job order, from the parts of every shard of the
/// study `key` with these `jobs` and `options`.
///
/// Errors (exit code 2, naming the folder): a part of another study, shards of different
/// partitions, a shard missing or given twice, a job with no record or with two, a record
/// whose run had another spec than the job's, a damaged record or frame.
pub fn assemble(
    key: &str,
    jobs: &[Job],
    parts: &[Part],
    options: &Options,
) -> Result<Vec<Result<Outcome, Failed>>, CliError> {
    let mut shards = Vec::new();
    for p in parts {
        let (shard, study, held) = p.index()?;
        if study != key {
            return Err(CliError::input(format!("{}: holds the runs of {study}, not of {key}", p.source)));
        }
        // A shard of another list of runs (other schemes, resolutions or dimensions) would
        // cover the wrong runs even where the labels agree.
        let owned: Vec<&str> =
            jobs.iter().enumerate().filter(|(i, _)| shard.owns(*i)).map(|(_, j)| j.label.as_str()).collect();
        if held != owned {
            return Err(CliError::input(format!(
                "{} holds runs {} as shard {shard}, but shard {shard} of this command's runs is {}: other flags",
                p.source,
                held.join(","),
                owned.join(",")
            )));
        }
        shards.push((p.source.clone(), shard));
    }
    check_cover(&shards).map_err(CliError::input)?;
    let mut out = Vec::new();
    for job in jobs {
        let name = format!("runs/{key}/{}.json", job.label);
        let file = format!("{}.json", job.label);
        let mut holders = parts.iter().filter(|p| p.files.contains_key(&file));
        let Some(part) = holders.next() else {
            let dirs: Vec<&str> = parts.iter().map(|p| p.source.as_str()).collect();
            return Err(CliError::input(format!("run {} is in none of {}", job.label, dirs.join(", "))));
        };
        if let Some(other) = holders.next() {
            return Err(CliError::input(format!(
                "run {} is in both {} and {}: overlapping shards",
                job.label, part.source, other.source
            )));
        }
        let bad = |e: String| CliError::input(format!("{}: {name}: {e}", part.source));
        let record: Value = serde_json::from_slice(&part.files[&file]).map_err(|e| bad(e.to_string()))?;
        let want = fingerprint(&job.spec, options);
        let got = record["spec"].as_str().unwrap_or("");
        if got != want {
            return Err(bad(format!(
                "run with other problem, scheme or run flags than this command's: {}",
                difference(got, &want)
            )));
        }
        out.push(if let Some(f) = record.get("failed") {
            let code = uint(&f["code"], "failed.code").map_err(bad)? as u8;
            Err(Failed { code, message: text(&f["message"], "failed.message").map_err(bad)?.to_owned() })
        } else {
            let frame = part.files.get(&format!("{}.hdf5", job.label));
            Ok(outcome(job, &record, frame, options).map_err(bad)?)
        });
    }
    Ok(out)
}

/// How a study command runs its jobs: from `--merge` folders, or this process's shard (the
/// whole, a `--shard`, or an MPI rank's). A `--shard` run writes its part under `out` (and
/// says so on `log`); under MPI the parts are gathered on rank 0, which writes them under
/// `out` as one part of the whole. A one-process study keeps its records in memory (it has
/// nothing to merge), but goes through them all the same. `None` on a process that prints
/// nothing: a `--shard` run or an MPI rank other than 0.
pub fn outcomes(
    key: &str,
    jobs: &[Job],
    options: &Options,
    flags: (Option<Shard>, &[PathBuf], Option<&Path>),
    log: &mut dyn std::io::Write,
    run_job: impl FnMut(&Job) -> Result<Outcome, Failed>,
) -> Result<Option<Vec<Result<Outcome, Failed>>>, CliError> {
    let (shard_flag, merge, out) = flags;
    if !merge.is_empty() {
        if shard_flag.is_some() {
            return Err(CliError::input("--merge: not with --shard (a merge runs nothing)"));
        }
        if !crate::ranks::Ranks::current().is_root() {
            return Ok(None);
        }
        let parts = merge.iter().map(|d| Part::read(d, key)).collect::<Result<Vec<_>, _>>()?;
        return assemble(key, jobs, &parts, options).map(Some);
    }
    let ranks = crate::ranks::Ranks::current();
    let shard = ranks.shard_of(shard_flag)?;
    if !shard.is_whole() && !ranks.is_parallel() && out.is_none() {
        return Err(CliError::input("--shard: give --out DIR for the shard's runs (merged later with --merge)"));
    }
    let part = execute(key, jobs, shard, options, run_job)?;
    if let Some(dir) = out
        && !shard.is_whole()
        && !ranks.is_parallel()
    {
        part.write(dir, key)?;
        let at = dir.join("runs").join(key);
        writeln!(log, "shard {shard}: runs written to {}; merge every shard's --out with --merge", at.display())?;
        return Ok(None);
    }
    let Some(all) = ranks.gather(part.to_bytes())? else { return Ok(None) };
    let parts = all
        .iter()
        .enumerate()
        .map(|(rank, b)| Part::from_bytes(b, format!("rank {rank}")))
        .collect::<Result<Vec<_>, _>>()?;
    if ranks.is_parallel()
        && let Some(dir) = out
    {
        // Every rank's runs, saved by rank 0 as one part of the whole.
        let mut whole = Part { source: dir.display().to_string(), files: BTreeMap::new() };
        for p in &parts {
            whole
                .files
                .extend(p.files.iter().filter(|(k, _)| k.as_str() != INDEX).map(|(k, v)| (k.clone(), v.clone())));
        }
        let labels: Vec<&str> = jobs.iter().map(|j| j.label.as_str()).collect();
        let index = json!({ "study": key, "shard": Shard::WHOLE.to_string(), "jobs": labels });
        whole.files.insert(INDEX.into(), serde_json::to_vec_pretty(&index).map_err(CliError::input)?);
        whole.write(dir, key)?;
    }
    assemble(key, jobs, &parts, options).map(Some)
}
