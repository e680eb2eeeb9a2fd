//! `exofmu sweep slurm`: a campaign as a Slurm array job, one shard per array task, and a merge
//! job that runs after all of them (`--dependency=afterok`). The two sbatch scripts are written
//! into the output folder, readable and editable; `--submit` also hands them to sbatch.
//!
//! ```text
//!   OUT/slurm/shards.sbatch   --array=1-N: exofmu sweep run --shard $SLURM_ARRAY_TASK_ID/N --resume
//!   OUT/slurm/merge.sbatch    exofmu sweep merge OUT/shards/shard-*-of-N.csv --out OUT
//!   OUT/shards/               shard-k-of-N.csv (and .partial/.lock while a task runs)
//!   OUT/logs/                 one log per task and the merge's
//! ```

use std::path::{Path, PathBuf};
use std::process::Command;

use anyhow::{bail, Context, Result};

use crate::files::write_atomically;
use crate::models::ModelFile;
use crate::sweep::load_campaign;

/// The options of `exofmu sweep slurm`.
#[derive(clap::Args)]
pub struct SlurmArgs {
    /// The campaign file (`models/campaigns/*.toml`, or `embedded:models/campaigns/NAME.toml`).
    campaign: String,
    /// Array tasks, one shard each (1 ..= the campaign's runs).
    #[arg(long)]
    shards: usize,
    /// Output folder, on a filesystem that every node mounts at the same path: the scripts, the
    /// shard files, the logs and the merged results go there.
    #[arg(long, default_value = "out/sweep-slurm")]
    out: PathBuf,
    /// Slurm partition (default: the cluster's default partition).
    #[arg(long)]
    partition: Option<String>,
    /// Time limit of each array task: MM, MM:SS, HH:MM:SS, D-HH, D-HH:MM or D-HH:MM:SS.
    #[arg(long, default_value = "01:00:00")]
    time: String,
    /// Time limit of the merge job (same forms as --time).
    #[arg(long, default_value = "00:30:00")]
    merge_time: String,
    /// CPUs of each array task; the shard runs on that many threads.
    #[arg(long, default_value_t = 1)]
    cpus_per_task: usize,
    /// Memory of each task, as sbatch takes it: an integer with an optional K, M, G or T suffix.
    #[arg(long)]
    mem: Option<String>,
    /// Memory of the merge job (same form as --mem): it holds every row, about 0.8 GB per 10^6
    /// rows (docs/scale.md).
    #[arg(long)]
    merge_mem: Option<String>,
    /// Slurm account to charge.
    #[arg(long)]
    account: Option<String>,
    /// Job name (the merge job is NAME-merge).
    #[arg(long, default_value = "exofmu-sweep")]
    job_name: String,
    /// Most array tasks running at once (sbatch's `--array=1-N%M`).
    #[arg(long)]
    max_running: Option<usize>,
    /// The exofmu binary that the tasks run (default: this one). Every node must reach it.
    #[arg(long)]
    exofmu: Option<PathBuf>,
    /// Submit both scripts with sbatch (the merge job depends on the array job).
    #[arg(long)]
    submit: bool,
    /// Overwrite scripts written before.
    #[arg(long)]
    force: bool,
}

/// Characters allowed in a partition, account or job name: enough for real names, none that the
/// shell or sbatch's own parser would read specially.
fn check_name(option: &str, value: &str) -> Result<()> {
    let ok = !value.is_empty()
        && value
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || "._-+,".contains(c));
    if !ok {
        bail!("{option} `{value}`: must be non-empty, of letters, digits and . _ - + , only");
    }
    Ok(())
}

/// sbatch's time forms; each field all digits (the rule is the option's doc).
fn check_time(option: &str, value: &str) -> Result<()> {
    let (days, rest) = match value.split_once('-') {
        Some((d, r)) => (Some(d), r),
        None => (None, value),
    };
    let fields: Vec<&str> = rest.split(':').collect();
    let digits = |s: &str| !s.is_empty() && s.chars().all(|c| c.is_ascii_digit());
    let shape_ok = match days {
        Some(d) => digits(d) && (1..=3).contains(&fields.len()),
        None => (1..=3).contains(&fields.len()),
    };
    if !shape_ok || !fields.iter().all(|f| digits(f)) {
        bail!("{option} `{value}`: expected MM, MM:SS, HH:MM:SS, D-HH, D-HH:MM or D-HH:MM:SS");
    }
    if fields
        .iter()
        .chain(days.iter())
        .all(|f| f.chars().all(|c| c == '0'))
    {
        bail!("{option} `{value}`: must be longer than zero");
    }
    Ok(())
}

fn check_mem(option: &str, value: &str) -> Result<()> {
    let number = value.trim_end_matches(['K', 'M', 'G', 'T']);
    let ok = value.len() - number.len() <= 1
        && !number.is_empty()
        && number.chars().all(|c| c.is_ascii_digit())
        && number.chars().any(|c| c != '0');
    if !ok {
        bail!("{option} `{value}`: expected an integer > 0 with an optional K, M, G or T suffix (e.g. 2G)");
    }
    Ok(())
}

/// Quotes a word for bash (single quotes; a quote inside becomes '\'').
fn quote(word: &str) -> String {
    format!("'{}'", word.replace('\'', r"'\''"))
}

fn absolute(path: &Path, what: &str) -> Result<PathBuf> {
    std::fs::canonicalize(path)
        .with_context(|| format!("{what} {}: cannot resolve the path", path.display()))
}

fn path_text(path: &Path, option: &str) -> Result<String> {
    match path.to_str() {
        Some(s) if !s.contains('\n') => Ok(s.to_owned()),
        _ => bail!(
            "{option} {}: the path must be UTF-8 without line breaks (it is written into the scripts)",
            path.display()
        ),
    }
}

/// Writes the two scripts and, with `--submit`, submits them.
pub fn run(args: &SlurmArgs, budget: &exo_sim::Budget) -> Result<()> {
    let campaign_file = ModelFile::parse(&args.campaign)?;
    let loaded = load_campaign(&campaign_file)?;
    let c = &loaded.campaign;
    let n = args.shards;
    check_args(args, c.runs)?;
    // The largest shard against the budget now, not on the cluster.
    let shard_runs = c.runs.div_ceil(n);
    c.check_budget(
        shard_runs.saturating_mul(c.controllers.len()),
        loaded.base.scenario.simulation.plant_substeps,
        budget,
    )
    .with_context(|| format!("campaign file {campaign_file} with --shards {n}"))?;
    let paths = script_paths(args, &campaign_file)?;
    let header = format!(
        "# Written by `exofmu sweep slurm` for the campaign\n\
         #   {campaign_file}\n\
         # ({} runs x {} controllers, fingerprint {}) in {n} shards. Edit it freely.\n\
         # OUT, the folder below, must be on a filesystem that every node mounts at the same path\n\
         # (the shard files, the logs and the merged results are written there), and every node\n\
         # must run the exofmu binary below.\n\
         #   OUT = {out}\n\
         #   exofmu = {exofmu}\n",
        c.runs,
        c.controllers.len(),
        c.fingerprint(),
        out = paths.out,
        exofmu = paths.exofmu,
    );
    let (shards_text, merge_text) = scripts(args, &paths, &header, budget);
    write_atomically(&paths.shards_sh, shards_text.as_bytes())?;
    write_atomically(&paths.merge_sh, merge_text.as_bytes())?;
    submit_or_show(args, &paths)
}

/// The option values that sbatch or the campaign constrain, checked before anything is written.
fn check_args(args: &SlurmArgs, runs: usize) -> Result<()> {
    let n = args.shards;
    if n == 0 || n > runs {
        bail!("--shards {n}: must be 1 ..= the campaign's runs ({runs}), one shard per array task");
    }
    if !(1..=crate::MAX_THREADS).contains(&args.cpus_per_task) {
        bail!(
            "--cpus-per-task {}: must be 1..={}",
            args.cpus_per_task,
            crate::MAX_THREADS
        );
    }
    if args.max_running == Some(0) {
        bail!("--max-running 0: must be ≥ 1");
    }
    check_time("--time", &args.time)?;
    check_time("--merge-time", &args.merge_time)?;
    for (option, value) in [("--mem", &args.mem), ("--merge-mem", &args.merge_mem)] {
        if let Some(m) = value {
            check_mem(option, m)?;
        }
    }
    for (option, value) in [
        ("--partition", args.partition.as_deref()),
        ("--account", args.account.as_deref()),
        ("--job-name", Some(args.job_name.as_str())),
    ] {
        if let Some(v) = value {
            check_name(option, v)?;
        }
    }
    Ok(())
}

/// The absolute paths written into the scripts, and the scripts' own paths.
struct ScriptPaths {
    exofmu: String,
    campaign_arg: String,
    out: String,
    shards_sh: PathBuf,
    merge_sh: PathBuf,
}

/// Resolves the paths (the tasks start in another folder on another node: every path in the
/// scripts is absolute), creates OUT's folders and refuses scripts written before without --force.
fn script_paths(args: &SlurmArgs, campaign_file: &ModelFile) -> Result<ScriptPaths> {
    let exofmu = match &args.exofmu {
        Some(p) => {
            if !p.is_file() {
                bail!("--exofmu {}: no such file", p.display());
            }
            absolute(p, "--exofmu")?
        }
        None => std::env::current_exe().context("cannot find the running exofmu binary")?,
    };
    let exofmu = path_text(&exofmu, "--exofmu")?;
    let campaign_arg = match campaign_file {
        ModelFile::Disk(p) => path_text(&absolute(p, "campaign file")?, "campaign file")?,
        ModelFile::Embedded(_) => args.campaign.clone(),
    };
    for sub in ["slurm", "shards", "logs"] {
        let d = args.out.join(sub);
        std::fs::create_dir_all(&d).with_context(|| format!("cannot create {}", d.display()))?;
    }
    let out = path_text(&absolute(&args.out, "--out")?, "--out")?;
    // sbatch splits #SBATCH lines at blanks and expands % in --output.
    if out.contains(|c: char| c.is_whitespace() || c == '%') {
        bail!("--out {out}: must not contain blanks or % (it is written into #SBATCH --output)");
    }
    let shards_sh = Path::new(&out).join("slurm/shards.sbatch");
    let merge_sh = Path::new(&out).join("slurm/merge.sbatch");
    for p in [&shards_sh, &merge_sh] {
        if p.exists() && !args.force {
            bail!(
                "{} exists: pass --force to overwrite it (or choose another --out)",
                p.display()
            );
        }
    }
    Ok(ScriptPaths {
        exofmu,
        campaign_arg,
        out,
        shards_sh,
        merge_sh,
    })
}

/// The texts of the array job's script and the merge job's script.
fn scripts(
    args: &SlurmArgs,
    paths: &ScriptPaths,
    header: &str,
    budget: &exo_sim::Budget,
) -> (String, String) {
    let n = args.shards;
    let out = &paths.out;
    let budget_flags = format!(
        "--max-steps {} --max-memory-mib {} --max-csv-mib {} --max-runs {}",
        budget.max_steps,
        budget.max_memory_bytes / crate::MIB,
        budget.max_csv_bytes / crate::MIB,
        budget.max_runs
    );
    let mut common = String::new();
    for (key, value) in [
        ("partition", args.partition.as_deref()),
        ("account", args.account.as_deref()),
    ] {
        if let Some(v) = value {
            common.push_str(&format!("#SBATCH --{key}={v}\n"));
        }
    }
    let array = match args.max_running {
        Some(m) => format!("1-{n}%{m}"),
        None => format!("1-{n}"),
    };
    let mem_line = |m: &Option<String>| {
        m.as_ref()
            .map_or_else(String::new, |m| format!("#SBATCH --mem={m}\n"))
    };
    let (mem, merge_mem) = (mem_line(&args.mem), mem_line(&args.merge_mem));
    let (q_exofmu, q_campaign, q_out) =
        (quote(&paths.exofmu), quote(&paths.campaign_arg), quote(out));
    let shards_text = format!(
        "#!/bin/bash\n\
         {header}\
         # One array task per shard: task k runs shard k/{n} (the runs r with r mod {n} = k - 1) on\n\
         # its CPUs, into OUT/shards/shard-k-of-{n}.csv. --resume: a task that was killed, timed\n\
         # out or requeued continues from its .partial file. A shard already finished is left as\n\
         # it is. Two tasks given the same shard: the second refuses (the shard is locked).\n\
         # A failed task cancels the merge job (it can no longer run); run the task again with\n\
         #   id=$(sbatch --parsable --array=K {shards})\n\
         # and merge after it:  sbatch --dependency=afterok:$id {merge}\n\
         #SBATCH --job-name={name}\n\
         #SBATCH --array={array}\n\
         #SBATCH --cpus-per-task={cpus}\n\
         #SBATCH --ntasks=1\n\
         #SBATCH --time={time}\n\
         {mem}{common}\
         #SBATCH --requeue\n\
         #SBATCH --output={out}/logs/shard-%a-of-{n}.log\n\
         set -euo pipefail\n\
         k=\"$SLURM_ARRAY_TASK_ID\"\n\
         if [ -e {q_out}/shards/\"shard-$k-of-{n}.csv\" ]; then\n\
         \x20   echo \"shard $k/{n} is finished already\"\n\
         \x20   exit 0\n\
         fi\n\
         exec {q_exofmu} {budget_flags} \\\n\
         \x20   sweep run {q_campaign} --out {q_out}/shards \\\n\
         \x20   --shard \"$k/{n}\" --resume --threads \"${{SLURM_CPUS_PER_TASK:-{cpus}}}\"\n",
        name = args.job_name,
        shards = paths.shards_sh.display(),
        merge = paths.merge_sh.display(),
        cpus = args.cpus_per_task,
        time = args.time,
    );
    let merge_text = format!(
        "#!/bin/bash\n\
         {header}\
         # The merge: runs after every array task succeeded (sbatch --dependency=afterok:<array\n\
         # job>); refuses, naming the missing runs, if a shard is missing or unfinished. Writes\n\
         # OUT/runs.csv, summary.md, summary.json, settling.png and worst/.\n\
         #SBATCH --job-name={name}-merge\n\
         #SBATCH --cpus-per-task=1\n\
         #SBATCH --ntasks=1\n\
         #SBATCH --time={time}\n\
         {merge_mem}{common}\
         #SBATCH --kill-on-invalid-dep=yes\n\
         #SBATCH --output={out}/logs/merge.log\n\
         set -euo pipefail\n\
         shards=()\n\
         for k in $(seq 1 {n}); do shards+=({q_out}/shards/\"shard-$k-of-{n}.csv\"); done\n\
         exec {q_exofmu} {budget_flags} \\\n\
         \x20   sweep merge {q_campaign} \"${{shards[@]}}\" --out {q_out} --force\n",
        name = args.job_name,
        time = args.merge_time,
    );
    (shards_text, merge_text)
}

/// Names the scripts written and either says how to submit them or, with `--submit`, submits them.
fn submit_or_show(args: &SlurmArgs, paths: &ScriptPaths) -> Result<()> {
    let (shards_sh, merge_sh, out, n) =
        (&paths.shards_sh, &paths.merge_sh, &paths.out, args.shards);
    println!("array job script: {}", shards_sh.display());
    println!("merge job script: {}", merge_sh.display());
    if !args.submit {
        println!(
            "submit with:\n  id=$(sbatch --parsable {})\n  sbatch --dependency=afterok:$id {}",
            shards_sh.display(),
            merge_sh.display()
        );
        return Ok(());
    }
    let array_id = sbatch(&[], shards_sh)?;
    let merge_id = sbatch(&[format!("--dependency=afterok:{array_id}")], merge_sh)?;
    println!("submitted array job {array_id} ({n} tasks) and merge job {merge_id}");
    println!("results: {out}/runs.csv once job {merge_id} has run");
    Ok(())
}

/// Runs `sbatch --parsable [extra] script` and returns the job id (`ID` or `ID;cluster`).
fn sbatch(extra: &[String], script: &Path) -> Result<String> {
    let output = Command::new("sbatch")
        .arg("--parsable")
        .args(extra)
        .arg(script)
        .output()
        .context("cannot run sbatch (is Slurm's client installed and on PATH?)")?;
    let stdout = String::from_utf8_lossy(&output.stdout);
    if !output.status.success() {
        bail!(
            "sbatch {} failed ({}): {}",
            script.display(),
            output.status,
            String::from_utf8_lossy(&output.stderr).trim()
        );
    }
    let id = stdout.trim().split(';').next().unwrap_or("");
    if id.is_empty() || !id.chars().all(|c| c.is_ascii_digit()) {
        bail!(
            "sbatch {}: expected a job id from --parsable, got `{}`",
            script.display(),
            stdout.trim()
        );
    }
    Ok(id.to_owned())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sbatch_values_are_checked_by_their_rules() {
        for ok in ["30", "30:00", "01:00:00", "2-12", "2-12:30", "2-12:30:00"] {
            assert!(check_time("--time", ok).is_ok(), "{ok}");
        }
        for bad in ["", "1h", "1:2:3:4", "-1", "2-", "0", "00:00:00", "1-2-3"] {
            let e = check_time("--time", bad).unwrap_err().to_string();
            assert!(e.starts_with(&format!("--time `{bad}`")), "{e}");
        }
        assert!(check_mem("--mem", "2G").is_ok() && check_mem("--mem", "500").is_ok());
        for bad in ["", "G", "2GB", "0M", "-1", "1.5G"] {
            let e = check_mem("--merge-mem", bad).unwrap_err().to_string();
            assert!(e.starts_with(&format!("--merge-mem `{bad}`")), "{e}");
        }
        assert!(check_name("--partition", "gpu_a100-short").is_ok());
        let e = check_name("--account", "a b").unwrap_err().to_string();
        assert!(
            e.contains("--account `a b`") && e.contains("letters"),
            "{e}"
        );
        assert_eq!(quote("it's"), r"'it'\''s'");
    }
}
