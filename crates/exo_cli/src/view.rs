//! `exofmu view RUN_DIR`: one self-contained HTML page of a run (the arm in 3D posed from the
//! recorded q(t), the reference ghost, e1 and τ plots, a time slider), offline, with no server.
//!
//! The page gets the chain's joint frames and the links' visuals from [`exo_rigid::ArmDescription`]
//! (the URDF parsed once, in Rust) and composes the transforms itself in float64
//! (`assets/view/view.js`), so its poses can be checked against `exo_rigid`'s forward kinematics.
//! three.js (vendored, `assets/view/vendor/three/`) only draws.

use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use exo_model::N_JOINTS;
use exo_rigid::{ArmDescription, JointKind, VisualShape};
use nalgebra::{Isometry3, Vector3};
use serde_json::{json, Value};

use crate::models::{self, ModelFile};

const TEMPLATE: &str = include_str!("../assets/view/view.html");
const VIEW_JS: &str = include_str!("../assets/view/view.js");
const RENDER_JS: &str = include_str!("../assets/view/render.js");
const THREE_JS: &str = include_str!("../assets/view/vendor/three/three.module.min.js");
const THREE_LICENSE: &str = include_str!("../assets/view/vendor/three/LICENSE");
/// The vendored three.js (npm `three`), named in the page next to its licence.
pub const THREE_VERSION: &str = "0.170.0";

/// Every CSV row before this time is kept: the torque spike and the observer's convergence.
pub const DETAIL_S: f64 = 0.1;
/// After [`DETAIL_S`], rows are thinned to at most this many, evenly spaced in time; a 10 s run
/// then makes a page of about 1.7 MB.
pub const MAX_LATER_SAMPLES: usize = 2000;

/// The page's file name inside the run folder.
pub const PAGE_NAME: &str = "view.html";

/// The per-joint columns the page needs, by `timeseries.csv` prefix (see README "What the outputs
/// mean") and the page's key.
const SERIES: [(&str, &str); 4] = [
    ("q_rad", "q_rad"),
    ("q_ref_rad", "q_ref_rad"),
    ("e1_rad", "e1_rad"),
    ("tau_nm", "tau_nm"),
];

const PLANT_COLOURS: [&str; 4] = ["#3a6fd8", "#d8573a", "#8a3ad8", "#3ab0d8"];

/// One run's samples as the page holds them: time and, per series of [`SERIES`], one row of
/// `N_JOINTS` values per kept sample.
#[derive(Debug, Clone, PartialEq)]
pub struct Samples {
    /// Time of each kept sample (s).
    pub t_s: Vec<f64>,
    /// Per series of [`SERIES`], per kept sample, the joint values.
    pub series: Vec<Vec<[f64; N_JOINTS]>>,
    /// Rows in the CSV before thinning.
    pub rows_in_csv: usize,
}

/// Reads `timeseries.csv` and keeps the rows the page shows (see [`DETAIL_S`]).
pub fn read_samples(csv_path: &Path) -> Result<Samples> {
    let file = csv_path.display();
    let mut reader = csv::Reader::from_path(csv_path).with_context(|| {
        format!("cannot open {file} (a run folder of `exofmu reproduce` has one)")
    })?;
    let header = reader
        .headers()
        .with_context(|| format!("{file}: cannot read the header"))?
        .clone();
    let column = |name: &str| {
        header.iter().position(|h| h == name).with_context(|| {
            format!("{file}: the header has no column `{name}` (expected the columns of `exofmu reproduce`)")
        })
    };
    let t_col = column("t_s")?;
    let mut cols = Vec::new();
    for (prefix, _) in SERIES {
        let c: Vec<usize> = (1..=N_JOINTS)
            .map(|j| column(&format!("{prefix}_{j}")))
            .collect::<Result<_>>()?;
        cols.push(c);
    }
    let mut t_all = Vec::new();
    let mut rows: Vec<Vec<[f64; N_JOINTS]>> = vec![Vec::new(); SERIES.len()];
    for (n, record) in reader.records().enumerate() {
        let line = n + 2;
        let record = record.with_context(|| format!("{file}: line {line} is not valid CSV"))?;
        let value = |c: usize| -> Result<f64> {
            let text = record.get(c).unwrap_or("");
            let v: f64 = text.trim().parse().map_err(|_| {
                anyhow::anyhow!(
                    "{file}: line {line}, column `{}`: `{text}` is not a number",
                    &header[c]
                )
            })?;
            if !v.is_finite() {
                bail!(
                    "{file}: line {line}, column `{}`: {v} must be finite",
                    &header[c]
                );
            }
            Ok(v)
        };
        let t = value(t_col)?;
        if let Some(&last) = t_all.last() {
            if t <= last {
                bail!("{file}: line {line}, column `t_s`: {t} must be greater than the row before ({last})");
            }
        }
        t_all.push(t);
        for (s, c) in cols.iter().enumerate() {
            let mut row = [0.0; N_JOINTS];
            for (j, &col) in c.iter().enumerate() {
                row[j] = value(col)?;
            }
            rows[s].push(row);
        }
    }
    if t_all.len() < 2 {
        bail!(
            "{file}: needs at least 2 rows of data, found {}",
            t_all.len()
        );
    }
    let keep = thin(&t_all);
    Ok(Samples {
        t_s: keep.iter().map(|&i| t_all[i]).collect(),
        series: rows
            .iter()
            .map(|r| keep.iter().map(|&i| r[i]).collect())
            .collect(),
        rows_in_csv: t_all.len(),
    })
}

/// Indices of the rows kept: all before [`DETAIL_S`], then at least (end − DETAIL_S) /
/// [`MAX_LATER_SAMPLES`] apart, and the last row.
fn thin(t: &[f64]) -> Vec<usize> {
    let end = t[t.len() - 1];
    let spacing = (end - DETAIL_S).max(0.0) / MAX_LATER_SAMPLES as f64;
    let mut keep = Vec::new();
    let mut next = DETAIL_S;
    for (i, &ti) in t.iter().enumerate() {
        if ti < DETAIL_S || i + 1 == t.len() || ti >= next {
            keep.push(i);
            if ti >= DETAIL_S {
                next = ti + spacing;
            }
        }
    }
    keep
}

fn pose_json(pose: &Isometry3<f64>) -> (Value, Value) {
    let r = pose.rotation.to_rotation_matrix();
    let rows: Vec<f64> = (0..9).map(|k| r[(k / 3, k % 3)]).collect();
    (json!(pose.translation.vector.as_slice()), json!(rows))
}

/// The chain (joint frames) and the links' visuals, as the page's FK reads them.
fn arm_json(arm: &ArmDescription) -> (Value, Value, Vec<String>) {
    let bodies: Vec<Value> = arm
        .bodies
        .iter()
        .map(|b| {
            let (p, r) = pose_json(&b.joint_origin);
            let axis: Vector3<f64> = b.axis.into_inner();
            json!({
                "joint": b.joint,
                "parent": b.parent,
                "kind": match b.kind { JointKind::Revolute => "revolute", JointKind::Prismatic => "prismatic" },
                "origin_p": p,
                "origin_R": r,
                "axis": axis.as_slice(),
            })
        })
        .collect();
    let mut notes = Vec::new();
    let links: Vec<Value> = arm
        .links
        .iter()
        .map(|l| {
            let (p, r) = pose_json(&l.pose_in_body);
            let visuals: Vec<Value> = l
                .visuals
                .iter()
                .filter_map(|v| {
                    let (op, or) = pose_json(&v.origin);
                    let mut shape = match &v.shape {
                        VisualShape::Box { size_m } => json!({"shape": "box", "size_m": size_m}),
                        VisualShape::Cylinder { radius_m, length_m } => {
                            json!({"shape": "cylinder", "radius_m": radius_m, "length_m": length_m})
                        }
                        VisualShape::Capsule { radius_m, length_m } => {
                            json!({"shape": "capsule", "radius_m": radius_m, "length_m": length_m})
                        }
                        VisualShape::Sphere { radius_m } => {
                            json!({"shape": "sphere", "radius_m": radius_m})
                        }
                        VisualShape::Mesh { filename } => {
                            notes.push(format!("mesh {filename} of {} not drawn", l.link));
                            return None;
                        }
                    };
                    shape["origin_p"] = op;
                    shape["origin_R"] = or;
                    shape["rgba"] = json!(v.rgba);
                    Some(shape)
                })
                .collect();
            json!({"link": l.link, "body": l.body, "pose_p": p, "pose_R": r, "visuals": visuals})
        })
        .collect();
    (json!(bodies), json!(links), notes)
}

fn samples_json(name: &str, colour: &str, s: &Samples) -> Value {
    let mut v = json!({"name": name, "colour": colour, "t_s": s.t_s, "rows_in_csv": s.rows_in_csv});
    for ((_, key), rows) in SERIES.iter().zip(&s.series) {
        v[*key] = json!(rows);
    }
    v
}

/// Other plants' runs of the same scenario, if the output folder has them:
/// `<run>/../plants/<plant>/timeseries.csv`, by plant name.
fn plant_runs(run_dir: &Path) -> Result<Vec<(String, PathBuf)>> {
    // `reproduce` writes the plants' runs of scenario ID under OUT/plants/ID/, beside OUT/ID.
    let run_dir = run_dir
        .canonicalize()
        .unwrap_or_else(|_| run_dir.to_path_buf());
    let (Some(out), Some(id)) = (run_dir.parent(), run_dir.file_name()) else {
        return Ok(Vec::new());
    };
    let plants = out.join("plants").join(id);
    let Ok(entries) = std::fs::read_dir(&plants) else {
        return Ok(Vec::new());
    };
    let mut runs = Vec::new();
    for entry in entries {
        let entry = entry.with_context(|| format!("listing {}", plants.display()))?;
        let csv = entry.path().join("timeseries.csv");
        if csv.is_file() {
            runs.push((entry.file_name().to_string_lossy().into_owned(), csv));
        }
    }
    runs.sort();
    Ok(runs)
}

/// Writes the page of `run_dir` (a folder with `timeseries.csv`) posed on the arm of `arm_file`,
/// to `out` or `run_dir/view.html`; returns its path.
pub fn write_page(run_dir: &Path, arm_file: &ModelFile, out: Option<&Path>) -> Result<PathBuf> {
    if !run_dir.is_dir() {
        bail!(
            "run folder {}: not a folder (give `out/<scenario id>` of `exofmu reproduce`)",
            run_dir.display()
        );
    }
    let arm: ArmDescription =
        models::load_arm(arm_file).with_context(|| format!("arm file {arm_file}"))?;
    if arm.dof() != N_JOINTS {
        bail!(
            "arm file {arm_file}: the run has {N_JOINTS} joints, the arm {}",
            arm.dof()
        );
    }
    let main = read_samples(&run_dir.join("timeseries.csv"))?;
    let run_name = run_dir
        .canonicalize()
        .ok()
        .and_then(|p| p.file_name().map(|n| n.to_string_lossy().into_owned()))
        .unwrap_or_else(|| run_dir.display().to_string());
    let mut plants = vec![samples_json(
        &format!("{run_name} (recorded)"),
        PLANT_COLOURS[0],
        &main,
    )];
    for (k, (name, csv)) in plant_runs(run_dir)?.iter().enumerate() {
        let s = read_samples(csv)?;
        plants.push(samples_json(
            &format!("plant {name}"),
            PLANT_COLOURS[(k + 1) % PLANT_COLOURS.len()],
            &s,
        ));
    }
    let (bodies, links, mut notes) = arm_json(&arm);
    notes.insert(
        0,
        format!(
            "{} of {} CSV rows (all before {DETAIL_S} s) · three.js {THREE_VERSION} (MIT)",
            main.t_s.len(),
            main.rows_in_csv
        ),
    );
    let data = json!({
        "run": run_name,
        "bodies": bodies,
        "links": links,
        // The end-effector path follows the origin of the last link (link6: the wrist centre).
        "end_effector_link": arm.links.len() - 1,
        "plants": plants,
        "notes": notes,
        "three_licence": THREE_LICENSE,
    });
    // `</` inside a <script> element would end it early.
    let data_text = serde_json::to_string(&data)
        .context("serialising the page data")?
        .replace("</", "<\\/");
    let title = html_escape(&format!("{run_name}, arm {arm_file}"));
    let page = TEMPLATE
        .replace("@@EXOFMU_TITLE@@", &title)
        .replacen("@@EXOFMU_VIEW_JS@@", VIEW_JS, 1)
        .replacen("@@EXOFMU_RENDER_JS@@", RENDER_JS, 1)
        .replacen("@@EXOFMU_DATA@@", &data_text, 1)
        .replacen("@@EXOFMU_THREE@@", THREE_JS, 1);
    let path = out.map_or_else(|| run_dir.join(PAGE_NAME), Path::to_path_buf);
    std::fs::write(&path, page).with_context(|| format!("writing {}", path.display()))?;
    Ok(path)
}

/// `reproduce --view`: a page in every scenario folder of `out` that has a `timeseries.csv`.
pub fn write_pages(out: &Path, arm_file: &ModelFile) -> Result<()> {
    let entries = std::fs::read_dir(out).with_context(|| format!("listing {}", out.display()))?;
    let mut dirs: Vec<PathBuf> = Vec::new();
    for e in entries {
        let p = e
            .with_context(|| format!("listing {}", out.display()))?
            .path();
        if p.join("timeseries.csv").is_file() {
            dirs.push(p);
        }
    }
    dirs.sort();
    for d in dirs {
        let page = write_page(&d, arm_file, None)?;
        println!("page {}", page.display());
    }
    Ok(())
}

fn html_escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    fn repo_arm(path: &str) -> ModelFile {
        ModelFile::Disk(repo(path))
    }

    fn repo(path: &str) -> PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../..")
            .join(path)
    }

    fn header() -> String {
        let mut h = vec!["t_s".to_owned()];
        for (prefix, _) in SERIES {
            h.extend((1..=N_JOINTS).map(|j| format!("{prefix}_{j}")));
        }
        h.join(",")
    }

    fn write_run(dir: &Path, rows: usize, period_s: f64) {
        std::fs::create_dir_all(dir).unwrap();
        let mut text = header() + "\n";
        for i in 0..rows {
            let t = i as f64 * period_s;
            let mut row = vec![format!("{t}")];
            row.extend((0..SERIES.len() * N_JOINTS).map(|k| format!("{:e}", (t + k as f64).sin())));
            text += &(row.join(",") + "\n");
        }
        std::fs::write(dir.join("timeseries.csv"), text).unwrap();
    }

    #[test]
    fn ten_seconds_keep_the_first_tenth_whole_and_fit_in_two_megabytes() {
        let tmp = tempfile::tempdir().unwrap();
        let run = tmp.path().join("4.1");
        write_run(&run, 10_001, 1e-3);
        let s = read_samples(&run.join("timeseries.csv")).unwrap();
        assert_eq!(s.rows_in_csv, 10_001);
        assert_eq!(s.t_s.iter().filter(|&&t| t < DETAIL_S).count(), 100);
        assert!(
            s.t_s.len() <= 100 + MAX_LATER_SAMPLES + 1,
            "{}",
            s.t_s.len()
        );
        assert_eq!(*s.t_s.last().unwrap(), 10.0);
        let page =
            write_page(&run, &repo_arm("models/arms/puma560-5dof-paper.toml"), None).unwrap();
        let size = std::fs::metadata(&page).unwrap().len();
        assert!(size < 2_000_000, "page of a 10 s run: {size} bytes");
        let text = std::fs::read_to_string(&page).unwrap();
        assert!(!text.contains("@@EXOFMU_"), "every placeholder is filled");
        assert!(
            text.contains("three.js authors"),
            "the three.js licence is in the page"
        );
    }

    #[test]
    fn plants_beside_the_run_are_overlaid() {
        let tmp = tempfile::tempdir().unwrap();
        write_run(&tmp.path().join("4.1"), 50, 1e-3);
        write_run(&tmp.path().join("plants/4.1/rapier"), 50, 1e-3);
        // Plants of another scenario are not overlaid.
        write_run(&tmp.path().join("plants/4.2/paper"), 50, 1e-3);
        let page = write_page(
            &tmp.path().join("4.1"),
            &repo_arm("models/arms/puma560-5dof-paper.toml"),
            None,
        )
        .unwrap();
        let text = std::fs::read_to_string(page).unwrap();
        assert!(text.contains("\"name\":\"plant rapier\""));
        assert!(!text.contains("\"name\":\"plant paper\""));
    }

    #[test]
    fn bad_run_folders_are_named_with_the_rule() {
        let tmp = tempfile::tempdir().unwrap();
        let arm = repo_arm("models/arms/puma560-5dof-paper.toml");
        let err = write_page(&tmp.path().join("nope"), &arm, None).unwrap_err();
        assert!(format!("{err:#}").contains("not a folder"), "{err:#}");
        let err = write_page(tmp.path(), &arm, None).unwrap_err();
        assert!(format!("{err:#}").contains("timeseries.csv"), "{err:#}");
        let csv = tmp.path().join("timeseries.csv");
        std::fs::write(&csv, "t_s,q_rad_1\n0,1\n").unwrap();
        let err = write_page(tmp.path(), &arm, None).unwrap_err();
        assert!(
            format!("{err:#}").contains("no column `q_rad_2`"),
            "{err:#}"
        );
        write_run(tmp.path(), 3, 1e-3);
        let text = std::fs::read_to_string(&csv).unwrap();
        std::fs::write(&csv, text.replace("\n0,", "\n0,x")).unwrap();
        let err = write_page(tmp.path(), &arm, None).unwrap_err();
        assert!(format!("{err:#}").contains("line 2"), "{err:#}");
        assert!(format!("{err:#}").contains("is not a number"), "{err:#}");
    }
}
