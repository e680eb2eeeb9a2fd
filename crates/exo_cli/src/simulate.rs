//! `exofmu simulate`: run any FMI 2.0 or 3.0 Co-Simulation FMU with inputs from CSV and outputs
//! to CSV, in the calling sequence of `fmpy simulate` (fmi.md §b), so that the two can be
//! compared. Both versions go through `cosim_master`'s [`FmuInstance`]; an FMI 3.0 array takes
//! one CSV column per element (`y[1]`, `y[2]`, …); Binary and Clock outputs are not recorded.

use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use cosim_master::{FmuInstance, LoadedFmu, Port, PortKind};
use fmi_import::Causality;

/// What to run.
pub struct SimulateArgs {
    /// The `.fmu`.
    pub fmu: PathBuf,
    /// Start time (s).
    pub start_time_s: f64,
    /// Stop time (s).
    pub stop_time_s: f64,
    /// Communication step (s).
    pub step_s: f64,
    /// Input CSV: `time,<input names>`, zero-order hold.
    pub input: Option<PathBuf>,
    /// Output CSV (stdout when absent).
    pub output: Option<PathBuf>,
    /// Start values, set in the Instantiated state.
    pub start_values: Vec<(String, String)>,
    /// Variables to record (default: every output).
    pub outputs: Vec<String>,
    /// The limits of the run.
    pub budget: exo_sim::Budget,
}

/// Inputs as a table: times and one column per input variable.
struct Inputs {
    variables: Vec<Port>,
    times: Vec<f64>,
    rows: Vec<Vec<String>>,
}

fn read_inputs(fmu: &LoadedFmu, path: &Path) -> Result<Inputs> {
    let context = || format!("input file {}", path.display());
    let mut reader = csv::Reader::from_path(path).with_context(context)?;
    let header: Vec<String> = reader
        .headers()
        .with_context(context)?
        .iter()
        .map(str::to_owned)
        .collect();
    if header.first().map(String::as_str) != Some("time") {
        bail!(
            "input file {}: the first column must be `time`",
            path.display()
        );
    }
    let mut variables = Vec::new();
    for name in &header[1..] {
        let v = fmu.port(name).with_context(|| {
            format!(
                "input file {}: column `{name}` is not a variable of the FMU",
                path.display()
            )
        })?;
        if v.causality != Causality::Input {
            bail!(
                "input file {}: `{name}` is not an input (causality {:?})",
                path.display(),
                v.causality
            );
        }
        variables.push(v.clone());
    }
    let (mut times, mut rows) = (Vec::new(), Vec::new());
    for (line, record) in reader.records().enumerate() {
        let record = record.with_context(context)?;
        let row_number = line + 2;
        let time: f64 = record
            .get(0)
            .unwrap_or("")
            .trim()
            .parse()
            .with_context(|| {
                format!("input file {}: row {row_number}: bad time", path.display())
            })?;
        if times.last().is_some_and(|&last| time < last) {
            bail!(
                "input file {}: row {row_number}: time {time} goes backwards",
                path.display()
            );
        }
        times.push(time);
        rows.push(record.iter().skip(1).map(|s| s.trim().to_owned()).collect());
    }
    Ok(Inputs {
        variables,
        times,
        rows,
    })
}

fn set_value(instance: &mut dyn FmuInstance, v: &Port, text: &str) -> Result<()> {
    let bad = || format!("value `{text}` for `{}` ({})", v.name, v.type_name);
    if v.elements != 1 {
        bail!(
            "`{}` is an array of {} elements: set a scalar",
            v.name,
            v.elements
        );
    }
    let vr = [v.value_reference];
    match v.kind {
        PortKind::Real => instance.set_real(&vr, &[text.parse::<f64>().with_context(bad)?])?,
        PortKind::Integer => {
            instance.set_integer(&vr, &[text.parse::<i64>().with_context(bad)?])?
        }
        PortKind::Boolean => {
            let value = match text.to_ascii_lowercase().as_str() {
                "true" | "1" => true,
                "false" | "0" => false,
                _ => bail!("{}: expected true, false, 1 or 0", bad()),
            };
            instance.set_boolean(&vr, &[value])?
        }
        PortKind::String => instance.set_string(&vr, &[text])?,
        PortKind::Other => bail!("`{}` is a {}: not settable here", v.name, v.type_name),
    }
    Ok(())
}

fn apply_inputs(instance: &mut dyn FmuInstance, inputs: &Inputs, t: f64) -> Result<()> {
    // Zero-order hold: the last row at or before t.
    let k = inputs.times.partition_point(|&x| x <= t);
    let Some(row) = k.checked_sub(1).and_then(|k| inputs.rows.get(k)) else {
        return Ok(());
    };
    for (v, text) in inputs.variables.iter().zip(row) {
        set_value(instance, v, text).with_context(|| format!("input at t = {t}"))?;
    }
    Ok(())
}

/// Reused buffers of [`record`].
#[derive(Default)]
struct Buffers {
    reals: Vec<f64>,
    ints: Vec<i64>,
    bools: Vec<bool>,
    strings: Vec<String>,
}

fn record(
    instance: &mut dyn FmuInstance,
    outputs: &[Port],
    t: f64,
    row: &mut Vec<String>,
    b: &mut Buffers,
) -> Result<()> {
    row.clear();
    row.push(format!("{t:?}"));
    for v in outputs {
        let vr = [v.value_reference];
        let n = v.elements;
        match v.kind {
            PortKind::Real => {
                b.reals.resize(n, 0.0);
                instance.get_real(&vr, &mut b.reals)?;
                row.extend(b.reals.iter().map(|x| format!("{x:?}")));
            }
            PortKind::Integer => {
                b.ints.resize(n, 0);
                instance.get_integer(&vr, &mut b.ints)?;
                row.extend(b.ints.iter().map(i64::to_string));
            }
            PortKind::Boolean => {
                b.bools.resize(n, false);
                instance.get_boolean(&vr, &mut b.bools)?;
                row.extend(b.bools.iter().map(|x| u8::from(*x).to_string()));
            }
            PortKind::String => {
                b.strings.resize(n, String::new());
                instance.get_string(&vr, &mut b.strings)?;
                row.extend(b.strings.iter().cloned());
            }
            PortKind::Other => {}
        }
    }
    Ok(())
}

/// The CSV header names of the recorded variables (arrays: `name[i]`, 1-based).
fn header_names(outputs: &[Port]) -> Vec<String> {
    let mut names = vec!["time".to_owned()];
    for v in outputs {
        if v.elements == 1 {
            names.push(v.name.clone());
        } else {
            names.extend((1..=v.elements).map(|i| format!("{}[{i}]", v.name)));
        }
    }
    names
}

/// The variables to record: `--outputs`, or every output that has a CSV form.
fn chosen_outputs(fmu: &LoadedFmu, requested: &[String]) -> Result<Vec<Port>> {
    if requested.is_empty() {
        return Ok(fmu
            .ports()
            .iter()
            .filter(|v| v.causality == Causality::Output && v.kind != PortKind::Other)
            .cloned()
            .collect());
    }
    requested
        .iter()
        .map(|name| {
            let v = fmu
                .port(name)
                .cloned()
                .with_context(|| format!("--outputs: `{name}` is not a variable of the FMU"))?;
            if v.kind == PortKind::Other {
                bail!("--outputs: `{name}` is a {}: no CSV form", v.type_name);
            }
            Ok(v)
        })
        .collect()
}

/// The number of communication steps of `[t0, t1]` with step `h`, which must be whole.
fn grid_steps(t0: f64, t1: f64, h: f64) -> Result<f64> {
    if !(h.is_finite() && h > 0.0) {
        bail!("--step must be finite and > 0, got {h}");
    }
    if !(t0.is_finite() && t1.is_finite() && t1 >= t0) {
        bail!("--stop-time {t1} must be finite and not before --start-time {t0}");
    }
    let steps_f = (t1 - t0) / h;
    let steps = steps_f.round();
    if (steps_f - steps).abs() > 1e-6 * steps.max(1.0) {
        bail!("--step {h} must divide the interval [{t0}, {t1}] into whole steps");
    }
    Ok(steps)
}

/// Refuses a run over the budget: its steps, and its CSV of `columns` values per row.
fn check_budget(args: &SimulateArgs, steps: f64, columns: usize) -> Result<()> {
    let (t0, t1, h) = (args.start_time_s, args.stop_time_s, args.step_s);
    let (keys, values) = (
        "--start-time, --stop-time, --step",
        format!(
            "{} s, {} s, {} s",
            exo_sim::show(t0),
            exo_sim::show(t1),
            exo_sim::show(h)
        ),
    );
    args.budget
        .check(exo_sim::Limit::Steps, steps, keys, &values)?;
    let csv_bytes = (steps + 1.0) * (columns as f64 + 1.0) * exo_sim::CSV_BYTES_PER_VALUE;
    args.budget.check(
        exo_sim::Limit::Csv,
        csv_bytes,
        &format!("{keys}, --outputs"),
        &format!("{values}, {columns} values per row"),
    )?;
    Ok(())
}

/// An instance of `fmu` with the `--start` values set, initialized (the inputs at t0 applied
/// inside initialization mode), ready to step.
fn initialized_instance(
    fmu: &LoadedFmu,
    args: &SimulateArgs,
    inputs: Option<&Inputs>,
) -> Result<Box<dyn FmuInstance>> {
    // Debug logging on, so that an FMU's own explanation reaches the error (pythonfmu, for one,
    // logs nothing otherwise); the importer keeps only its last messages.
    let options = fmi_import::InstanceOptions {
        visible: false,
        logging_on: true,
    };
    let mut instance = fmu.instantiate(fmu.model_identifier(), options)?;
    for (name, value) in &args.start_values {
        let v = fmu
            .port(name)
            .with_context(|| format!("--start: `{name}` is not a variable of the FMU"))?;
        set_value(instance.as_mut(), v, value)
            .with_context(|| format!("--start {name}={value}"))?;
    }
    instance.enter_initialization(args.start_time_s, Some(args.stop_time_s))?;
    if let Some(inputs) = inputs {
        apply_inputs(instance.as_mut(), inputs, args.start_time_s)?;
    }
    instance.exit_initialization()?;
    Ok(instance)
}

/// Where the FMU ended the run itself, and what it said (FMI's request to terminate).
type EndedByFmu = Option<(f64, Option<String>)>;

/// Steps `instance` over the grid and writes the header and a row at every point; stops after
/// the point a terminating step reached (as fmpy), and says where.
fn write_rows(
    instance: &mut dyn FmuInstance,
    outputs: &[Port],
    inputs: Option<&Inputs>,
    (t0, h, steps): (f64, f64, f64),
    writer: &mut csv::Writer<Box<dyn std::io::Write>>,
) -> Result<EndedByFmu> {
    let columns: usize = outputs.iter().map(|v| v.elements).sum();
    writer.write_record(header_names(outputs))?;
    let mut row = Vec::with_capacity(columns + 1);
    let mut buffers = Buffers::default();
    record(instance, outputs, t0, &mut row, &mut buffers)?;
    writer.write_record(&row)?;
    let mut ended_by_fmu = None;
    for k in 0..steps as u64 {
        let t = t0 + k as f64 * h;
        if let Some(inputs) = inputs {
            apply_inputs(instance, inputs, t)?;
        }
        let outcome = instance
            .do_step(t, h)
            .with_context(|| format!("DoStep at t = {t}"))?;
        // The grid point, as fmpy computes it (no running sum); the point a terminating
        // step reached is the last row (as fmpy).
        let next = t0 + (k + 1) as f64 * h;
        let reached = outcome.last_successful_time_s.unwrap_or(next);
        record(instance, outputs, reached, &mut row, &mut buffers)?;
        writer.write_record(&row)?;
        if outcome.terminate_requested {
            ended_by_fmu = Some((reached, outcome.message));
            break;
        }
    }
    writer.flush()?;
    Ok(ended_by_fmu)
}

/// Runs the FMU and writes the CSV.
pub fn simulate(args: &SimulateArgs) -> Result<()> {
    let (t0, t1, h) = (args.start_time_s, args.stop_time_s, args.step_s);
    let steps = grid_steps(t0, t1, h)?;
    let fmu = LoadedFmu::from_file(&args.fmu)
        .with_context(|| format!("loading {}", args.fmu.display()))?;
    let outputs = chosen_outputs(&fmu, &args.outputs)?;
    if let Some(v) = outputs.iter().find(|v| v.elements == 0) {
        bail!(
            "`{}`: the array's extent is not known from the structural parameters' start values",
            v.name
        );
    }
    let columns: usize = outputs.iter().map(|v| v.elements).sum();
    check_budget(args, steps, columns)?;
    let inputs = match &args.input {
        Some(path) => Some(read_inputs(&fmu, path)?),
        None => None,
    };
    let mut instance = initialized_instance(&fmu, args, inputs.as_ref())?;

    // A file output is written under `<output>.partial` and renamed when the run is complete, so
    // a failed or interrupted run never leaves a CSV that looks finished.
    let partial = args.output.as_ref().map(|p| {
        let mut name = p.as_os_str().to_owned();
        name.push(".partial");
        PathBuf::from(name)
    });
    let sink: Box<dyn std::io::Write> = match &partial {
        Some(path) => Box::new(
            std::fs::File::create(path).with_context(|| format!("creating {}", path.display()))?,
        ),
        None => Box::new(std::io::stdout()),
    };
    let mut writer = csv::Writer::from_writer(sink);
    let result = write_rows(
        instance.as_mut(),
        &outputs,
        inputs.as_ref(),
        (t0, h, steps),
        &mut writer,
    );
    if let Ok(Some((t_s, message))) = &result {
        // Not an error (FMI 2.0's Discard + fmi2Terminated, FMI 3.0's terminateSimulation: the
        // FMU asks to end, and fmpy ends there too), but never silent: the rows stop early.
        let said = message
            .as_deref()
            .map_or(String::new(), |m| format!("; FMU log: {m}"));
        eprintln!(
            "note: the FMU asked to end the simulation at t = {t_s} s (stop time {t1} s); the output ends there{said}"
        );
    }
    match (result.map(|_| ()), &args.output, &partial) {
        (Ok(()), Some(output), Some(partial)) => std::fs::rename(partial, output)
            .with_context(|| format!("renaming {} to {}", partial.display(), output.display())),
        (Err(e), Some(_), Some(partial)) => Err(e.context(format!(
            "the rows up to the failure are in {} (incomplete)",
            partial.display()
        ))),
        (result, _, _) => result,
    }
}
