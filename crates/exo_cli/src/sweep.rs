//! `exofmu sweep`: the fixed-time campaign, sharded, resumable, merged, summarised and plotted.

use std::collections::BTreeSet;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use anyhow::{bail, Context, Result};
use exo_campaign::{
    describe_runs, merge, overlay, read_csv, run_jobs, shard_jobs, write_csv, Campaign,
    CampaignSummary, JobResult, Shard, WorstRuns,
};
use plotters::prelude::*;

pub use crate::files::write_atomically;
use crate::load::{load_merged_table, load_scenario, LoadedScenario};
use crate::models::ModelFile;
use crate::plots::COLORS;

/// A campaign file with its base scenario.
pub struct LoadedCampaign {
    /// The campaign file.
    pub path: ModelFile,
    /// The campaign.
    pub campaign: Campaign,
    /// The base scenario, loaded and checked.
    pub base: LoadedScenario,
    /// The base scenario as one merged TOML table (jobs overlay it).
    pub base_table: toml::Table,
}

/// Reads and checks a campaign file and its base scenario.
pub fn load_campaign(path: &ModelFile) -> Result<LoadedCampaign> {
    let text = path.read()?;
    let campaign =
        Campaign::from_toml_str(&text).with_context(|| format!("campaign file {path}"))?;
    let context = || format!("campaign file {path}: key `base_scenario`");
    let base_path = path
        .resolve(&campaign.base_scenario)
        .with_context(context)?;
    let base = load_scenario(&base_path).with_context(context)?;
    let base_table = load_merged_table(&base_path)?;
    Ok(LoadedCampaign {
        path: path.clone(),
        campaign,
        base,
        base_table,
    })
}

/// Where a sweep writes, and what it may do with earlier results.
pub struct SweepArgs {
    /// Output folder.
    pub out: PathBuf,
    /// Which shard.
    pub shard: Shard,
    /// Continue an interrupted shard from its `.partial` file.
    pub resume: bool,
    /// Overwrite earlier results.
    pub force: bool,
}

fn shard_file(out: &Path, shard: Shard) -> PathBuf {
    if shard == Shard::ALL {
        out.join("runs.csv")
    } else {
        out.join(format!("shard-{}-of-{}.csv", shard.index, shard.count))
    }
}

fn partial_of(path: &Path) -> PathBuf {
    let mut p = path.as_os_str().to_owned();
    p.push(".partial");
    PathBuf::from(p)
}

/// The exclusive lock on a shard's output, held while the shard runs. Two processes given the same
/// shard (the same `--out` and `--shard`, e.g. an array task submitted twice) would append to one
/// `.partial` file and interleave rows; the second one is refused instead. The lock is an OS file
/// lock (flock), so a task killed by SIGKILL or by its scheduler releases it with its process and
/// a requeued task can `--resume` at once: no stale lock file to clear by hand.
struct ShardLock {
    path: PathBuf,
    _file: std::fs::File,
}

impl ShardLock {
    fn take(final_csv: &Path, shard: Shard) -> Result<Self> {
        let mut name = final_csv.as_os_str().to_owned();
        name.push(".lock");
        let path = PathBuf::from(name);
        let mut file = std::fs::OpenOptions::new()
            .create(true)
            .truncate(false)
            .read(true)
            .write(true)
            .open(&path)
            .with_context(|| format!("cannot open the lock file {}", path.display()))?;
        // Fully qualified: std's File::try_lock (Rust 1.89) is above the workspace's rust-version.
        match fs4::FileExt::try_lock(&file) {
            Ok(()) => {}
            Err(fs4::TryLockError::WouldBlock) => {
                let holder = std::fs::read_to_string(&path).unwrap_or_default();
                let holder = holder.trim();
                bail!(
                    "shard {}/{} in {} is being run by another process ({}): refusing to run it twice at once (the other one's files are left alone)",
                    shard.index,
                    shard.count,
                    final_csv.parent().unwrap_or(Path::new(".")).display(),
                    if holder.is_empty() { "its lock file is empty" } else { holder },
                );
            }
            Err(fs4::TryLockError::Error(e)) => {
                bail!("cannot lock {}: {e}", path.display())
            }
        }
        // Who holds it, for the refusal above (the lock itself is the flock, not this text).
        file.set_len(0)
            .and_then(|()| writeln!(file, "pid {} on {}", std::process::id(), host_name()))
            .with_context(|| format!("cannot write the lock file {}", path.display()))?;
        Ok(Self { path, _file: file })
    }
}

impl Drop for ShardLock {
    fn drop(&mut self) {
        // Removed while still locked, so that a finished folder holds no lock files. A process
        // that opened it just before then locks the unlinked file and finds the finished shard,
        // which it refuses to overwrite without --force.
        std::fs::remove_file(&self.path).ok();
    }
}

fn host_name() -> String {
    std::env::var("SLURMD_NODENAME")
        .ok()
        .or_else(|| std::fs::read_to_string("/proc/sys/kernel/hostname").ok())
        .map_or_else(|| "this host".to_owned(), |h| h.trim().to_owned())
}

/// Runs one shard; with the whole campaign (1/1) also writes the summary and the plot.
pub fn run(loaded: &LoadedCampaign, args: &SweepArgs, budget: &exo_sim::Budget) -> Result<()> {
    let c = &loaded.campaign;
    // The shard's jobs, before they are listed or anything is written.
    let shard_runs = c.runs / args.shard.count + usize::from(c.runs % args.shard.count != 0);
    c.check_budget(
        shard_runs.saturating_mul(c.controllers.len()),
        loaded.base.scenario.simulation.plant_substeps,
        budget,
    )
    .with_context(|| format!("campaign file {}", loaded.path))?;
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("cannot create {}", args.out.display()))?;
    let final_csv = shard_file(&args.out, args.shard);
    let _lock = ShardLock::take(&final_csv, args.shard)?;
    let partial = partial_of(&final_csv);
    if final_csv.exists() && !args.force {
        bail!(
            "{} exists: pass --force to overwrite it (or choose another --out)",
            final_csv.display()
        );
    }
    let mut done_rows: Vec<JobResult> = Vec::new();
    if partial.exists() {
        if args.resume {
            let text = std::fs::read_to_string(&partial)
                .with_context(|| format!("cannot read {}", partial.display()))?;
            done_rows = read_csv(&text, &partial.to_string_lossy(), true)?;
            let fingerprint = loaded.campaign.fingerprint();
            if let Some(r) = done_rows.iter().find(|r| r.campaign != fingerprint) {
                bail!(
                    "{}: row of run {} belongs to campaign {}, not {fingerprint}: the campaign file changed since; pass --force to start over",
                    partial.display(),
                    r.run,
                    r.campaign
                );
            }
        } else if !args.force {
            bail!(
                "{} is left from an interrupted run: pass --resume to continue it or --force to start over",
                partial.display()
            );
        }
    }
    let done: BTreeSet<(usize, String)> = done_rows
        .iter()
        .map(|r| (r.run, r.controller.clone()))
        .collect();
    let jobs = shard_jobs(c, args.shard, &done);
    // Rewrite the partial file with the rows kept (drops a truncated tail), then append.
    let mut text = Vec::new();
    write_csv(&mut text, &done_rows)?;
    if done_rows.is_empty() {
        text.clear();
    }
    std::fs::write(&partial, &text)
        .with_context(|| format!("cannot write {}", partial.display()))?;
    let file = std::fs::OpenOptions::new()
        .append(true)
        .open(&partial)
        .with_context(|| format!("cannot open {}", partial.display()))?;
    let writer = Mutex::new(
        csv::WriterBuilder::new()
            .has_headers(done_rows.is_empty())
            .from_writer(file),
    );
    let bar = crate::progress::Progress::new(jobs.len() as u64, "jobs");
    let write_error: Mutex<Option<String>> = Mutex::new(None);
    let constants = (&loaded.base.plant_constants, &loaded.base.nominal_constants);
    eprintln!(
        "sweep {}: {} jobs ({} done before) on {} threads",
        c.name,
        jobs.len(),
        done_rows.len(),
        rayon::current_num_threads()
    );
    let new_rows = run_jobs(
        c,
        &loaded.base.scenario,
        &loaded.base_table,
        constants,
        &jobs,
        |row| {
            if let Ok(mut w) = writer.lock() {
                if let Err(e) = w
                    .serialize(row)
                    .and_then(|_| w.flush().map_err(csv::Error::from))
                {
                    if let Ok(mut slot) = write_error.lock() {
                        slot.get_or_insert(e.to_string());
                    }
                }
            }
            bar.advance(1);
        },
    );
    bar.finish();
    if let Some(e) = write_error.into_inner().ok().flatten() {
        bail!("cannot append to {}: {e}", partial.display());
    }
    let mut rows = done_rows;
    rows.extend(new_rows);
    let (rows, _) = merge(c, vec![rows])?;
    let mut csv_text = Vec::new();
    write_csv(&mut csv_text, &rows)?;
    write_atomically(&final_csv, &csv_text)?;
    std::fs::remove_file(&partial).ok();
    println!("{} rows -> {}", rows.len(), final_csv.display());
    if args.shard == Shard::ALL {
        report(loaded, &rows, &args.out)?;
    }
    Ok(())
}

/// Merges shard CSVs into `runs.csv`, then writes the summary and the plot.
pub fn merge_files(
    loaded: &LoadedCampaign,
    files: &[PathBuf],
    out: &Path,
    force: bool,
) -> Result<()> {
    std::fs::create_dir_all(out).with_context(|| format!("cannot create {}", out.display()))?;
    let target = out.join("runs.csv");
    if target.exists() && !force {
        bail!("{} exists: pass --force to overwrite it", target.display());
    }
    let mut shards = Vec::new();
    // A shard file that was never written (its task failed or never ran) is reported with the
    // runs it would have held, not as a bare read error.
    let mut absent = Vec::new();
    for f in files {
        if !f.exists() {
            absent.push(f.display().to_string());
            continue;
        }
        let text =
            std::fs::read_to_string(f).with_context(|| format!("cannot read {}", f.display()))?;
        shards.push(read_csv(&text, &f.to_string_lossy(), false)?);
    }
    let (rows, missing) = merge(&loaded.campaign, shards)?;
    if !missing.is_empty() {
        bail!(
            "{} of {} runs are missing from the shards: {}{}; run (or --resume) the shards that hold them, then merge again",
            missing.len(),
            loaded.campaign.runs,
            describe_runs(&missing, loaded.campaign.runs),
            if absent.is_empty() {
                String::new()
            } else {
                format!(" (no such file: {})", absent.join(", "))
            }
        );
    }
    if !absent.is_empty() {
        bail!("no such shard file: {}", absent.join(", "));
    }
    let mut csv_text = Vec::new();
    write_csv(&mut csv_text, &rows)?;
    write_atomically(&target, &csv_text)?;
    println!("{} rows -> {}", rows.len(), target.display());
    report(loaded, &rows, out)
}

fn report(loaded: &LoadedCampaign, rows: &[JobResult], out: &Path) -> Result<()> {
    let c = &loaded.campaign;
    let scenario = &loaded.base.scenario;
    let bounds = scenario.bounds()?;
    let summary = CampaignSummary::compute(
        c,
        rows,
        bounds.as_ref(),
        scenario.control.observer.disturbance_rate_bound,
    );
    let mut md = summary.to_markdown(c);
    let worst = write_worst_cases(loaded, rows, &summary, &out.join("worst"))?;
    if !worst.is_empty() {
        md.push_str("\nPer controller, the slowest run that settled and the first (smallest |e1(0)|) that did not, as scenario files that reproduce them (`exofmu reproduce --scenario FILE`):\n\n");
        for (label, path) in &worst {
            md.push_str(&format!("- {label}: `{}`\n", path.display()));
        }
    }
    md.push_str("\n![settling time against initial error](settling.png)\n");
    write_atomically(&out.join("summary.md"), md.as_bytes())?;
    write_atomically(
        &out.join("summary.json"),
        serde_json::to_string_pretty(&summary)?.as_bytes(),
    )?;
    plot(&out.join("settling.png"), c, rows, bounds.as_ref())?;
    print!("{md}");
    std::io::stdout().flush().ok();
    Ok(())
}

/// Writes, per controller, the slowest run that settled and the first that did not (failed or
/// never settled) as scenario files; returns each file with what it reproduces.
fn write_worst_cases(
    loaded: &LoadedCampaign,
    rows: &[JobResult],
    summary: &CampaignSummary,
    dir: &Path,
) -> Result<Vec<(String, PathBuf)>> {
    let c = &loaded.campaign;
    let base_path = match &loaded.base.path {
        ModelFile::Disk(p) => {
            Some(std::fs::canonicalize(p).context("cannot resolve the base scenario's path")?)
        }
        ModelFile::Embedded(_) => None,
    };
    let mut written = Vec::new();
    for (spec, s) in c.controllers.iter().zip(&summary.controllers) {
        // The slowest run that settled, and (if any) the first run that did not: a failed run is
        // never reported as the slowest.
        let picked = WorstRuns::pick(rows, &spec.label);
        let cases = [
            picked.slowest_settled.map(|r| {
                let t = r.tracking_settle_s.unwrap_or(f64::NAN);
                (
                    r,
                    "",
                    format!("the slowest to settle of its {} runs, {t:.4} s", s.runs),
                )
            }),
            picked.first_unsettled.map(|r| {
                let what = match &r.error {
                    Some(e) => format!("failed ({e})"),
                    None => "did not settle".to_owned(),
                };
                let e1 = r.e1_norm_rad;
                (
                    r,
                    "unsettled-",
                    format!("the first of its runs that {what}, at |e1(0)| = {e1:.3e} rad"),
                )
            }),
        ];
        for (row, prefix, why) in cases.into_iter().flatten() {
            let draw = c.draw(row.run);
            let mut table = overlay(c, &loaded.base.scenario, &draw, spec, row.control_period_s);
            // Relative to the written file, so that the folder can move with the repository.
            std::fs::create_dir_all(dir)
                .with_context(|| format!("cannot create {}", dir.display()))?;
            let here = std::fs::canonicalize(dir)
                .with_context(|| format!("cannot resolve {}", dir.display()))?;
            let base = match &base_path {
                Some(p) => pathdiff::diff_paths(p, &here)
                    .unwrap_or_else(|| p.clone())
                    .to_string_lossy()
                    .into_owned(),
                None => loaded.base.path.to_string(),
            };
            table.insert("base".into(), toml::Value::String(base));
            table.insert(
                "id".into(),
                toml::Value::String(format!("{}-run{}", c.name, row.run)),
            );
            table.insert(
                "title".into(),
                toml::Value::String(format!(
                    "{}: run {} of campaign {} ({}), {why}",
                    spec.label, row.run, c.name, row.campaign
                )),
            );
            let path = dir.join(format!(
                "{}-{prefix}run{}.toml",
                crate::csv_out::slug(&spec.label),
                row.run
            ));
            let text = format!(
                "# Written by `exofmu sweep` from {}: reproduces run {} of {}.\n{}",
                loaded.path,
                row.run,
                spec.label,
                toml::to_string(&table)?
            );
            write_atomically(&path, text.as_bytes())?;
            written.push((format!("{}, run {}: {why}", spec.label, row.run), path));
        }
    }
    Ok(written)
}

/// Settling time against |e1(0)| on log axes, one colour per controller, with the bounds drawn in.
fn plot(
    path: &Path,
    c: &Campaign,
    rows: &[JobResult],
    bounds: Option<&exo_control::FixedTimeBounds>,
) -> Result<()> {
    let err = |e: &dyn std::fmt::Display| anyhow::anyhow!("plot {}: {e}", path.display());
    let root = BitMapBackend::new(path, (1100, 700)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(&e))?;
    let settled = rows.iter().filter_map(|r| r.tracking_settle_s);
    let t_max = settled
        .chain(bounds.map(|b| b.t_total_eq48))
        .fold(0.1_f64, f64::max)
        * 1.5;
    let t_min = rows
        .iter()
        .filter_map(|r| r.tracking_settle_s)
        .fold(t_max, f64::min)
        .max(1e-3)
        * 0.5;
    let (x_min, x_max) = (
        c.initial_error.min.max(1e-12) * 0.8,
        c.initial_error.max.max(1e-12) * 1.25,
    );
    let mut chart = ChartBuilder::on(&root)
        .caption(
            format!(
                "{}: settling time of max|e1| < {:e} rad",
                c.name, c.settling.tracking_tolerance_rad
            ),
            ("sans-serif", 22),
        )
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(60)
        .build_cartesian_2d((x_min..x_max).log_scale(), (t_min..t_max).log_scale())
        .map_err(|e| err(&e))?;
    chart
        .configure_mesh()
        .x_desc("|e1(0)| (rad)")
        .y_desc("settling time (s)")
        .draw()
        .map_err(|e| err(&e))?;
    if let Some(b) = bounds {
        for (name, t, color) in [
            ("T_o", b.t_observer, RGBColor(120, 120, 120)),
            ("T_r", b.t_reach, RGBColor(160, 100, 40)),
            ("T_s", b.t_sliding, RGBColor(40, 120, 160)),
            ("T = T_o + T_r + T_s (eq 48)", b.t_total_eq48, BLACK),
        ] {
            chart
                .draw_series(LineSeries::new(
                    [(x_min, t), (x_max, t)],
                    color.stroke_width(if name.starts_with("T =") { 2 } else { 1 }),
                ))
                .map_err(|e| err(&e))?
                .label(format!("{name} = {t:.3} s"))
                .legend(move |(x, y)| PathElement::new([(x, y), (x + 20, y)], color));
        }
    }
    for (i, spec) in c.controllers.iter().enumerate() {
        let color = COLORS[i % COLORS.len()];
        let mine: Vec<&JobResult> = rows.iter().filter(|r| r.controller == spec.label).collect();
        let unsettled = mine
            .iter()
            .filter(|r| r.tracking_settle_s.is_none())
            .count();
        let points: Vec<(f64, f64)> = mine
            .iter()
            .filter_map(|r| r.tracking_settle_s.map(|t| (r.e1_norm_rad, t)))
            .collect();
        chart
            .draw_series(points.iter().map(|p| Circle::new(*p, 3, color.filled())))
            .map_err(|e| err(&e))?
            .label(format!(
                "{} ({} runs{})",
                spec.label,
                mine.len(),
                if unsettled > 0 {
                    format!(", {unsettled} not settled, not drawn")
                } else {
                    String::new()
                }
            ))
            .legend(move |(x, y)| Circle::new((x + 10, y), 4, color.filled()));
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperLeft)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()
        .map_err(|e| err(&e))?;
    root.present().map_err(|e| err(&e))?;
    Ok(())
}
