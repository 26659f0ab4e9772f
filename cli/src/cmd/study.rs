//! `gdisph study`: one problem with several schemes, as a Markdown table, the seed's claims
//! checked on it, and one overlaid figure.
//!
//! Every scheme runs the same problem with the same resolution, kernel choice and time
//! stepping (the flags of `gdisph run`); each final frame is validated and given its figure of
//! merit ([`gdisph_validation::study::figures`]), and the seed's observations about the problem
//! are checked on the rows ([`gdisph_validation::study::claims`]).

use crate::CliError;
use crate::cmd;
use crate::cmd::run::SchemeArgs;
use crate::cmd::runs::{self, Failed, Job};
use crate::figure::map_grid;
use crate::figure::snapshots::{Canvas, draw};
use crate::markdown::{Table, num};
use crate::problem::{ProblemArgs, ProblemName, RegionArgs};
use clap::Args;
use gdisph_driver::problems::Problem;
use gdisph_kernel::schemes::SchemeKind;
use gdisph_validation::checker::{Options, Quantity};
use gdisph_validation::study::claims::claims;
use gdisph_validation::study::figures::{Figure, figure};
use gdisph_validation::study::{Entry, run_validated};
use std::io::Write;
use std::path::PathBuf;

/// β of the modified switch for `gdisph-beta` unless `--beta` says otherwise: the seed gives
/// no value, and the midpoint of [0, 1] halves the Balsara switch's departure from 1.
pub const DEFAULT_STUDY_BETA: f64 = 0.5;

/// Arguments of `gdisph study`.
#[derive(Debug, Args)]
#[command(allow_negative_numbers = true)]
// The run flags' single `--scheme` is replaced by this command's list.
#[command(mut_arg("scheme", |a| a.long("single-scheme").hide(true).required(false).default_value("gdisph")))]
pub struct StudyArgs {
    /// The problem.
    #[arg(value_enum)]
    pub problem: ProblemName,
    /// Problem parameters.
    #[command(flatten)]
    pub params: ProblemArgs,
    /// Run parameters shared by every scheme (`--beta` is β of gdisph-beta, default 0.5).
    #[command(flatten)]
    pub run: SchemeArgs,
    /// `all`, or a comma-separated list of ssph, ssph-noav (SSPH without artificial
    /// viscosity), ssph-ac, gdf, disph, gsph, gsph-case3-2, gdisph, gdisph-balsara,
    /// gdisph-beta (the β switch).
    #[arg(long, default_value = "all")]
    pub schemes: String,
    /// Outputs after t = 0 (Kelvin–Helmholtz: the mode amplitude's time series; default 28
    /// for Kelvin–Helmholtz, 1 otherwise).
    #[arg(long, value_parser = crate::cmd::riemann::count)]
    pub snapshots: Option<usize>,
    /// The region compared (`--xmin`, `--xmax`).
    #[command(flatten)]
    pub region: RegionArgs,
    /// Also write PROBLEM.md (the table and the claims) and PROBLEM.png (the figure) in this
    /// folder (created with any missing parents); with `--shard` (or under MPI) each run's
    /// result: `runs/study-PROBLEM/SCHEME.json`, its final frame `…/SCHEME.hdf5`, and
    /// `…/shard.json`.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Run only shard K of N (numbered from 1) of the schemes (the i-th scheme, counted from 0,
    /// belongs to shard i mod N + 1), writing their results under `--out`; merge the shards'
    /// folders with `--merge`.
    #[arg(long, value_parser = crate::args::shard, value_name = "K/N")]
    pub shard: Option<gdisph_validation::shard::Shard>,
    /// Run nothing: assemble the table, the claims and the figure from the `--out` folders of
    /// every shard of this study (the same flags), comma-separated.
    #[arg(long, value_delimiter = ',', value_name = "DIR,...")]
    pub merge: Vec<PathBuf>,
}

/// One scheme of a study: its label and how it is run.
#[derive(Clone, Debug, PartialEq)]
pub struct StudyScheme {
    /// The label in tables and figures.
    pub label: String,
    /// The scheme.
    pub scheme: SchemeKind,
    /// β of the modified switch.
    pub beta: Option<f64>,
    /// Artificial viscosity off (α_AV = β_AV = 0).
    pub no_viscosity: bool,
}

/// The schemes of `--schemes` (`all`: ssph-noav, every scheme, and gdisph-beta), β from
/// `beta`.
pub fn parse_schemes(list: &str, beta: Option<f64>) -> Result<Vec<StudyScheme>, CliError> {
    let names: Vec<String> = if list.trim() == "all" {
        let mut v: Vec<String> = SchemeKind::ALL.iter().map(|s| s.name().to_string()).collect();
        v.insert(1, "ssph-noav".into());
        v.push("gdisph-beta".into());
        v
    } else {
        list.split(',').map(|s| s.trim().to_string()).collect()
    };
    let mut out: Vec<StudyScheme> = Vec::new();
    for name in names {
        let s = match name.as_str() {
            "gdisph-beta" => StudyScheme {
                label: name,
                scheme: SchemeKind::GdisphBalsara,
                beta: Some(beta.unwrap_or(DEFAULT_STUDY_BETA)),
                no_viscosity: false,
            },
            "ssph-noav" => StudyScheme { label: name, scheme: SchemeKind::Ssph, beta: None, no_viscosity: true },
            _ => {
                let scheme = name.parse().map_err(|e| CliError::input(format!("--schemes '{name}': {e}")))?;
                StudyScheme { label: name, scheme, beta: None, no_viscosity: false }
            }
        };
        if out.iter().any(|o| o.label == s.label) {
            return Err(CliError::input(format!("--schemes: '{}' is listed twice", s.label)));
        }
        out.push(s);
    }
    if out.is_empty() {
        return Err(CliError::input("--schemes: no scheme"));
    }
    Ok(out)
}

/// A study's results: the runs that finished, and the schemes whose run failed (a scheme that
/// blows up on a problem is a result too), with the reason.
#[derive(Debug)]
pub struct Results {
    /// The finished runs, in the order of the schemes.
    pub entries: Vec<Entry>,
    /// (label, why) of every failed run.
    pub failures: Vec<(String, String)>,
}

/// The runs of the study: one per scheme, labelled as the scheme.
pub fn jobs(
    problem: ProblemName,
    params: &ProblemArgs,
    run: &SchemeArgs,
    schemes: &[StudyScheme],
    snapshots: usize,
) -> Result<Vec<Job>, CliError> {
    let mut jobs = Vec::new();
    for s in schemes {
        let mut r = run.clone();
        r.scheme = s.scheme;
        r.beta = s.beta;
        if s.no_viscosity {
            (r.alpha_av, r.beta_av) = (0.0, 0.0);
        }
        jobs.push(Job { label: s.label.clone(), spec: r.spec(problem, params, snapshots)? });
    }
    Ok(jobs)
}

/// Runs one scheme of the study (a run that fails is a result: its row says why).
pub fn run_job(job: &Job, options: &Options) -> Result<gdisph_validation::study::Outcome, Failed> {
    let bar = cmd::run::ProgressBar::new(false);
    let outcome = run_validated(&job.spec, options, |p| bar.update(p));
    bar.finish();
    outcome.map_err(|e| Failed { code: 1, message: e.to_string() })
}

/// The study's rows from its runs' outcomes, in the order of the schemes.
pub fn entries(
    jobs: &[Job],
    outcomes: Vec<Result<gdisph_validation::study::Outcome, Failed>>,
) -> Result<Results, CliError> {
    let mut results = Results { entries: Vec::new(), failures: Vec::new() };
    for (job, outcome) in jobs.iter().zip(outcomes) {
        match outcome.map_err(|f| f.message).and_then(|o| figure(&o).map(|f| (o, f)).map_err(|e| e.to_string())) {
            Ok((outcome, figure)) => results.entries.push(Entry { label: job.label.clone(), outcome, figure }),
            Err(e) => results.failures.push((job.label.clone(), e)),
        }
    }
    if results.entries.is_empty() {
        let why: Vec<String> = results.failures.iter().map(|(l, e)| format!("{l}: {e}")).collect();
        return Err(CliError::CheckFailed(format!("every run failed ({})", why.join("; "))));
    }
    Ok(results)
}

/// The study's Markdown: a heading, the table and the claims.
pub fn render(problem: &Problem, results: &Results) -> String {
    let entries = &results.entries;
    let first = &entries[0].outcome;
    let label = first.report.label;
    let has_l1 = entries.iter().any(|e| !e.outcome.report.fields.is_empty());
    let mut header: Vec<String> = vec!["scheme".into()];
    if has_l1 {
        header.extend(["L1 ρ".into(), format!("L1 {}", first.report.velocity), "L1 p".into()]);
    }
    header.extend(
        match problem {
            Problem::ShockTube(_) => {
                vec!["ringing max |v-u*|/Δu", "ringing rms", "post-shock ρ error"]
            }
            // One column, named by the figure itself so that the header says what is measured.
            Problem::Sedov(_) | Problem::PressureEquilibrium(_) => vec![entries[0].figure.name()],
            Problem::KelvinHelmholtz(_) => vec!["max M(t)/M(0)", "σ τ_KH (t ≤ τ_KH)", "velocity noise"],
        }
        .into_iter()
        .map(String::from),
    );
    header.extend(["ΔE/E".into(), "wall [s]".into()]);
    let mut table = Table::new(header);
    for e in entries {
        let o = &e.outcome;
        let mut row = vec![e.label.clone()];
        if has_l1 {
            for q in [Quantity::Rho, Quantity::V, Quantity::P] {
                row.push(num(o.report.field(q).map(|f| f.norms.l1)));
            }
        }
        match e.figure {
            Figure::ShockTube(p) => {
                row.push(num(p.map(|p| p.max_velocity_deviation)));
                row.push(num(p.map(|p| p.rms_velocity_deviation)));
                row.push(num(p.map(|p| p.density_error)));
            }
            Figure::Sedov(r) => row.push(num(r)),
            Figure::PressureEquilibrium(d) => row.push(num(Some(d))),
            Figure::KelvinHelmholtz(m) => {
                row.push(num(Some(m.growth_factor)));
                row.push(num(m.growth_rate));
                row.push(num(Some(m.velocity_noise)));
            }
        }
        row.push(num(Some(o.summary.energy_error)));
        row.push(format!("{:.1}", o.summary.wall_seconds));
        table.row(row);
    }
    for (label, _) in &results.failures {
        table.row([label.clone(), "failed".into()]);
    }
    let spec = &first.spec;
    let mut s = format!(
        "### {label}: {}D, n = {} ({} particles), t = {}\n\n",
        spec.dim, spec.n, first.summary.particles, first.report.time
    );
    s.push_str(&table.render());
    s.push_str(
        "\nKernels: the cubic spline, the Gaussian for GSPH. AV: α = 1, β = 2 (ssph-noav: none). \
         ΔE/E: relative drift of the total energy over the run. Figures: docs/equations.md §5 and \
         `gdisph_validation::study::figures`.\n",
    );
    for (label, why) in &results.failures {
        s.push_str(&format!("\n{label} failed: {why}.\n"));
    }
    let checked = claims(label, entries);
    if !checked.is_empty() {
        s.push_str("\nThe seed's observations, checked on this table:\n\n");
        for c in &checked {
            s.push_str(&format!("- {}: **{}** ({}; {})\n", c.statement, c.verdict.name(), c.test, c.evidence));
        }
    }
    s
}

/// Runs `gdisph study`.
pub fn run(a: &StudyArgs, out: &mut dyn Write) -> Result<(), CliError> {
    let schemes = parse_schemes(&a.schemes, a.run.beta)?;
    let problem = a.params.problem(a.problem)?;
    let snapshots = a.snapshots.unwrap_or(if matches!(problem, Problem::KelvinHelmholtz(_)) { 28 } else { 1 });
    let options = Options { region: a.region.region(&problem)?, ..Options::default() };
    let mut run = a.run.clone();
    run.beta = None;
    if let Some(dir) = &a.out {
        if dir.exists() && !dir.is_dir() {
            return Err(CliError::input(format!("--out {}: not a folder", dir.display())));
        }
        std::fs::create_dir_all(dir)
            .map_err(|e| CliError::input(format!("--out {}: cannot create the folder: {e}", dir.display())))?;
    }
    let jobs = jobs(a.problem, &a.params, &run, &schemes, snapshots)?;
    let flags = (a.shard, &a.merge[..], a.out.as_deref());
    let key = format!("study-{}", a.problem.name());
    let Some(outcomes) = runs::outcomes(&key, &jobs, &options, flags, out, |j| run_job(j, &options))? else {
        return Ok(());
    };
    let results = entries(&jobs, outcomes)?;
    let text = render(&problem, &results);
    let entries = &results.entries;
    write!(out, "{text}")?;
    if let Some(dir) = &a.out {
        let name = a.problem.name();
        cmd::riemann::write_atomically(&dir.join(format!("{name}.md")), |f| Ok(f.write_all(text.as_bytes())?))?;
        let labelled: Vec<_> = entries.iter().map(|e| (&e.outcome.snapshot, e.label.clone())).collect();
        let png = dir.join(format!("{name}.png"));
        let (width, height) = match problem {
            Problem::PressureEquilibrium(_) | Problem::KelvinHelmholtz(_) => {
                let (rows, cols) = map_grid(entries.len());
                (130 + 420 * cols, 420 * rows)
            }
            _ => (1400, 1000),
        };
        let canvas = Canvas { region: a.region, width, height, out: &png };
        draw(&canvas, &labelled, &problem, name)?;
    }
    Ok(())
}
