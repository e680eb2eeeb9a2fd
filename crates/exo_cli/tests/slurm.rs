//! `exofmu sweep slurm` without a cluster: the scripts it writes, run by bash as Slurm would run
//! them (one array task per shard, then the merge), give the one-process campaign; `--submit`
//! against a stand-in sbatch that records its arguments; the refusals; and the shard lock. The
//! same on a real Slurm: tests/scale/run.sh.

#![allow(clippy::unwrap_used)]

mod common;

use common::{exofmu, repo, stderr};

use std::path::Path;
use std::process::Command;

use exo_campaign::{read_csv, JobResult};

const CAMPAIGN: &str = "models/campaigns/ci-small.toml";

fn rows(path: &Path) -> Vec<JobResult> {
    let mut rows = read_csv(&std::fs::read_to_string(path).unwrap(), "x", false).unwrap();
    for r in &mut rows {
        r.wall_time_s = 0.0;
    }
    rows
}

fn bash(script: &Path, task: Option<usize>) -> std::process::Output {
    let mut c = Command::new("bash");
    c.arg(script).env("SLURM_CPUS_PER_TASK", "1");
    if let Some(k) = task {
        c.env("SLURM_ARRAY_TASK_ID", k.to_string());
    }
    c.output().unwrap()
}

#[test]
fn the_scripts_run_as_slurm_would_run_them_give_the_one_process_campaign() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("cluster");
    // `sweep slurm` in 3 shards into `out`, with the options given.
    let sweep_slurm = |options: &[&str]| {
        let mut args = vec![
            "sweep",
            "slurm",
            CAMPAIGN,
            "--shards",
            "3",
            "--out",
            out.to_str().unwrap(),
        ];
        args.extend_from_slice(options);
        exofmu(&args)
    };
    let o = sweep_slurm(&[
        "--partition",
        "short",
        "--mem",
        "2G",
        "--time",
        "0-00:20",
        "--merge-mem",
        "8G",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let printed = String::from_utf8_lossy(&o.stdout).into_owned();
    let shards_sh = out.join("slurm/shards.sbatch");
    let merge_sh = out.join("slurm/merge.sbatch");
    assert!(printed.contains(shards_sh.to_str().unwrap()), "{printed}");
    assert!(printed.contains(merge_sh.to_str().unwrap()), "{printed}");
    let text = std::fs::read_to_string(&shards_sh).unwrap();
    for line in [
        "#SBATCH --array=1-3\n",
        "#SBATCH --partition=short\n",
        "#SBATCH --mem=2G\n",
        "#SBATCH --time=0-00:20\n",
        "--shard \"$k/3\" --resume --threads \"${SLURM_CPUS_PER_TASK:-1}\"",
        "every node mounts at the same path",
    ] {
        assert!(text.contains(line), "{line} not in:\n{text}");
    }
    let merge_text = std::fs::read_to_string(&merge_sh).unwrap();
    assert!(merge_text.contains("#SBATCH --kill-on-invalid-dep=yes"));
    assert!(merge_text.contains("#SBATCH --mem=8G\n"), "{merge_text}");
    assert!(!text.contains("--mem=8G"), "the array's memory is --mem's");

    for k in 1..=3 {
        let o = bash(&shards_sh, Some(k));
        assert!(o.status.success(), "task {k}: {}", stderr(&o));
    }
    // A task run again after its shard finished is a no-op that succeeds (a requeue after the end).
    let o = bash(&shards_sh, Some(2));
    assert!(o.status.success());
    assert!(String::from_utf8_lossy(&o.stdout).contains("finished already"));
    let o = bash(&merge_sh, None);
    assert!(o.status.success(), "merge: {}", stderr(&o));

    let one = dir.path().join("one");
    let o = exofmu(&["sweep", "run", CAMPAIGN, "--out", one.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(rows(&out.join("runs.csv")), rows(&one.join("runs.csv")));
    assert_eq!(
        std::fs::read(out.join("summary.json")).unwrap(),
        std::fs::read(one.join("summary.json")).unwrap()
    );

    // Written again: refused unless --force.
    let o = sweep_slurm(&[]);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("shards.sbatch exists: pass --force"));
}

#[test]
fn submit_hands_both_scripts_to_sbatch_with_the_dependency() {
    let dir = tempfile::tempdir().unwrap();
    let bin = dir.path().join("bin");
    std::fs::create_dir_all(&bin).unwrap();
    let calls = dir.path().join("calls.txt");
    // A stand-in sbatch: records its arguments, answers job ids 41 then 42 as --parsable does.
    let fake = format!(
        "#!/bin/bash\necho \"$*\" >> {calls:?}\nn=$(wc -l < {calls:?})\necho \"$((40 + n));cluster\"\n"
    );
    std::fs::write(bin.join("sbatch"), fake).unwrap();
    Command::new("chmod")
        .args(["+x", bin.join("sbatch").to_str().unwrap()])
        .status()
        .unwrap();
    let path = format!("{}:{}", bin.display(), std::env::var("PATH").unwrap());
    let out = dir.path().join("o");
    let run = |sbatch_dir: &str| {
        Command::new(env!("CARGO_BIN_EXE_exofmu"))
            .args([
                "sweep", "slurm", CAMPAIGN, "--shards", "2", "--submit", "--force",
            ])
            .arg("--out")
            .arg(&out)
            .env("PATH", sbatch_dir)
            .current_dir(repo())
            .output()
            .unwrap()
    };
    let o = run(&path);
    assert!(o.status.success(), "{}", stderr(&o));
    let calls_text = std::fs::read_to_string(&calls).unwrap();
    let lines: Vec<&str> = calls_text.lines().collect();
    assert_eq!(lines.len(), 2, "{calls_text}");
    assert!(lines[0].starts_with("--parsable ") && lines[0].ends_with("shards.sbatch"));
    assert!(
        lines[1].starts_with("--parsable --dependency=afterok:41 ")
            && lines[1].ends_with("merge.sbatch"),
        "{calls_text}"
    );
    assert!(String::from_utf8_lossy(&o.stdout)
        .contains("submitted array job 41 (2 tasks) and merge job 42"));

    // sbatch that refuses: its message is in the error.
    std::fs::write(
        bin.join("sbatch"),
        "#!/bin/bash\necho 'sbatch: error: invalid partition specified: nope' >&2\nexit 1\n",
    )
    .unwrap();
    let o = run(&path);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("invalid partition specified: nope"),
        "{}",
        stderr(&o)
    );
    // No sbatch at all.
    let o = run(dir.path().join("empty").to_str().unwrap());
    assert!(stderr(&o).contains("cannot run sbatch"), "{}", stderr(&o));
}

#[test]
fn bad_options_are_refused_naming_the_option_the_value_and_the_rule() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().to_str().unwrap();
    // The shard counts out of range, then each option's own rule on a valid count (2).
    let bad_shards = [
        ("0", "--shards 0: must be 1 ..= the campaign's runs (6)"),
        ("7", "--shards 7: must be 1 ..= the campaign's runs (6)"),
    ]
    .map(|(n, expected)| (vec!["--shards", n], expected));
    let bad_options = [
        (["--time", "1h"], "--time `1h`: expected MM, MM:SS"),
        (
            ["--merge-time", "0"],
            "--merge-time `0`: must be longer than zero",
        ),
        (["--mem", "2GB"], "--mem `2GB`: expected an integer > 0"),
        (
            ["--partition", "a b"],
            "--partition `a b`: must be non-empty",
        ),
        (
            ["--cpus-per-task", "0"],
            "--cpus-per-task 0: must be 1..=1024",
        ),
        (
            ["--exofmu", "/no/such/exofmu"],
            "--exofmu /no/such/exofmu: no such file",
        ),
    ]
    .map(|([option, value], expected)| (vec!["--shards", "2", option, value], expected));
    for (extra, expected) in bad_shards.into_iter().chain(bad_options) {
        let mut args = vec!["sweep", "slurm", CAMPAIGN, "--out", out];
        args.extend_from_slice(&extra);
        let o = exofmu(&args);
        assert_eq!(o.status.code(), Some(2), "{extra:?}");
        assert!(stderr(&o).contains(expected), "{extra:?}: {}", stderr(&o));
    }
}

#[test]
fn a_shard_locked_by_another_process_is_refused_and_left_alone() {
    let dir = tempfile::tempdir().unwrap();
    let lock_path = dir.path().join("shard-1-of-2.csv.lock");
    let lock = std::fs::File::create(&lock_path).unwrap();
    // This test process plays the other task: it holds the shard's lock.
    fs4::FileExt::try_lock(&lock).unwrap();
    std::fs::write(&lock_path, "pid 4242 on node17\n").unwrap();
    let partial = dir.path().join("shard-1-of-2.csv.partial");
    std::fs::write(&partial, "not touched").unwrap();
    let run_shard = || {
        exofmu(&[
            "sweep",
            "run",
            CAMPAIGN,
            "--out",
            dir.path().to_str().unwrap(),
            "--shard",
            "1/2",
            "--resume",
        ])
    };
    let o = run_shard();
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("shard 1/2 in")
            && stderr(&o).contains("is being run by another process (pid 4242 on node17)"),
        "{}",
        stderr(&o)
    );
    assert_eq!(std::fs::read_to_string(&partial).unwrap(), "not touched");
    assert!(!dir.path().join("shard-1-of-2.csv").exists());
    // Once the other process is gone (its lock released), the shard runs and the lock goes.
    drop(lock);
    std::fs::remove_file(&partial).unwrap();
    let o = run_shard();
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(dir.path().join("shard-1-of-2.csv").exists());
    assert!(!lock_path.exists());
}
