//! One variable table per FMU: it generates `modelDescription.xml` (and the variable table of the
//! HTML documentation) and drives get/set dispatch, so the XML and the binary cannot disagree.
//!
//! A model lists [`Group`]s (one scalar, or one per joint: `name[1]`..`name[n]`) whose `slot` says
//! where the value lives in the model; [`variable_table!`](crate::variable_table) turns them into
//! a [`Table`] with O(1) lookup by value reference (vr = position in the table, index = vr + 1).
//! [`ModelDescription`] writes the XML; its GUID is the SHA-256 of the description written with an
//! empty GUID, so any change to the variables, units or flags changes it, and a stale binary/XML
//! pair is refused at instantiation.

use std::fmt::Write;

use sha2::{Digest, Sha256};

use crate::error::FmuError;
use crate::logger::LOG_CATEGORIES;
use crate::state::ModelState;

/// FMI base type.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Type {
    /// fmi2Real.
    Real,
    /// fmi2Integer.
    Integer,
    /// fmi2Boolean.
    Boolean,
}

/// What the variable is to the host.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Role {
    /// `causality="input"`, continuous.
    Input,
    /// `causality="output"`, continuous, `initial="calculated"`.
    Output,
    /// `causality="parameter"`, `variability="fixed"`: set before `fmi2ExitInitializationMode`.
    Parameter,
    /// `causality="parameter"`, `variability="tunable"`: may also change between steps.
    Tunable,
}

/// A group of variables: one scalar, or one per joint (`name[1]`..`name[n]`).
#[derive(Debug, Clone, Copy)]
pub struct Group<S: 'static> {
    /// Name, or base of the structured name.
    pub name: &'static str,
    /// Whether there is one per joint.
    pub per_joint: bool,
    /// Base type.
    pub ty: Type,
    /// Causality.
    pub role: Role,
    /// Unit (declared in UnitDefinitions).
    pub unit: Option<&'static str>,
    /// Start value per joint (1-based joint number; 0 for scalars); `None` for outputs.
    pub start: Option<fn(usize) -> f64>,
    /// Where the value lives.
    pub slot: S,
    /// Description in the modelDescription.
    pub description: &'static str,
}

impl<S> Group<S> {
    /// A fixed scalar parameter.
    pub const fn parameter(
        name: &'static str,
        ty: Type,
        unit: Option<&'static str>,
        start: fn(usize) -> f64,
        slot: S,
        description: &'static str,
    ) -> Self {
        Self {
            name,
            per_joint: false,
            ty,
            role: Role::Parameter,
            unit,
            start: Some(start),
            slot,
            description,
        }
    }

    /// A Real variable per joint.
    pub const fn joints(
        name: &'static str,
        role: Role,
        unit: &'static str,
        start: Option<fn(usize) -> f64>,
        slot: S,
        description: &'static str,
    ) -> Self {
        Self {
            name,
            per_joint: true,
            ty: Type::Real,
            role,
            unit: Some(unit),
            start,
            slot,
            description,
        }
    }
}

/// A start function returning a constant: `start_fn!(0.5)`.
#[macro_export]
macro_rules! start_fn {
    ($v:expr) => {{
        fn f(_: usize) -> f64 {
            $v
        }
        f as fn(usize) -> f64
    }};
}

/// One scalar variable: its group and joint (0-based; 0 for scalars).
#[derive(Debug, Clone, Copy)]
pub struct Variable<S: 'static> {
    /// Its group.
    pub group: &'static Group<S>,
    /// 0-based joint index (0 for scalars).
    pub joint: usize,
    /// Value reference.
    pub vr: u32,
}

impl<S> Variable<S> {
    /// The structured name, e.g. `q[3]`.
    pub fn name(&self) -> String {
        if self.group.per_joint {
            format!("{}[{}]", self.group.name, self.joint + 1)
        } else {
            self.group.name.to_owned()
        }
    }

    /// The 1-based ModelVariables index (what ModelStructure refers to).
    pub fn index(&self) -> usize {
        self.vr as usize + 1
    }

    /// The start value, if the variable has one.
    pub fn start(&self) -> Option<f64> {
        self.group.start.map(|f| {
            f(if self.group.per_joint {
                self.joint + 1
            } else {
                0
            })
        })
    }

    /// Refuses what the host may never set now: an output, or a fixed parameter after
    /// initialization (FMI 2.0: in StepComplete only inputs and tunable parameters).
    pub fn check_settable(&self, state: ModelState) -> Result<(), FmuError> {
        match self.group.role {
            Role::Output => Err(FmuError::error(format!(
                "`{}` is an output and cannot be set",
                self.name()
            ))),
            Role::Parameter if state == ModelState::STEP_COMPLETE => Err(FmuError::error(format!(
                "parameter `{}` is fixed: set it before fmi2ExitInitializationMode",
                self.name()
            ))),
            _ => Ok(()),
        }
    }

    /// The start value as the type writes it in the XML.
    pub fn format(&self, value: f64) -> String {
        match self.group.ty {
            Type::Real => format!("{value:?}"),
            Type::Integer => format!("{}", value as i64),
            Type::Boolean => (if value != 0.0 { "true" } else { "false" }).to_owned(),
        }
    }
}

/// Number of scalar variables of `groups` with `joints` joints.
pub const fn count<S>(groups: &[Group<S>], joints: usize) -> usize {
    let mut n = 0;
    let mut i = 0;
    while i < groups.len() {
        n += if groups[i].per_joint { joints } else { 1 };
        i += 1;
    }
    n
}

/// (group index, joint) for every value reference; `N` must be [`count`]`(groups, joints)`.
pub const fn lookup<S, const N: usize>(groups: &[Group<S>], joints: usize) -> [(u16, u16); N] {
    let mut table = [(0u16, 0u16); N];
    let (mut g, mut k) = (0, 0);
    while g < groups.len() {
        let n = if groups[g].per_joint { joints } else { 1 };
        let mut j = 0;
        while j < n {
            table[k] = (g as u16, j as u16);
            k += 1;
            j += 1;
        }
        g += 1;
    }
    assert!(k == N, "lookup size differs from the number of variables");
    table
}

/// The value reference of each group's first variable, and the variable count after the last
/// group (`G` = `groups.len()` + 1): group g holds `starts[g]..starts[g + 1]`.
pub const fn starts<S, const G: usize>(groups: &[Group<S>], joints: usize) -> [u32; G] {
    let mut starts = [0u32; G];
    let mut g = 0;
    while g < groups.len() {
        let n = if groups[g].per_joint { joints } else { 1 };
        starts[g + 1] = starts[g] + n as u32;
        g += 1;
    }
    assert!(
        g + 1 == G,
        "starts size differs from the number of groups + 1"
    );
    starts
}

/// The variables of an FMU in value-reference order, with O(1) lookup both ways: a scalar's
/// group and joint, and a group's (an FMI 3.0 variable's) value references.
#[derive(Debug)]
pub struct Table<S: 'static> {
    groups: &'static [Group<S>],
    lookup: &'static [(u16, u16)],
    starts: &'static [u32],
}

impl<S> Table<S> {
    /// A table over `groups`; `lookup` and `starts` come from [`lookup`] and [`starts`] (use
    /// [`variable_table!`](crate::variable_table)).
    pub const fn new(
        groups: &'static [Group<S>],
        lookup: &'static [(u16, u16)],
        starts: &'static [u32],
    ) -> Self {
        Self {
            groups,
            lookup,
            starts,
        }
    }

    /// Number of scalar variables.
    pub const fn len(&self) -> usize {
        self.lookup.len()
    }

    /// Whether the table is empty.
    pub const fn is_empty(&self) -> bool {
        self.lookup.is_empty()
    }

    /// The variable with value reference `vr`.
    #[inline]
    pub fn variable(&self, vr: u32) -> Option<Variable<S>> {
        let (g, j) = *self.lookup.get(vr as usize)?;
        Some(Variable {
            group: self.groups.get(g as usize)?,
            joint: j as usize,
            vr,
        })
    }

    /// The variable with value reference `vr` if it has type `ty`, else the unknown-variable
    /// error the host gets.
    #[inline]
    pub fn typed(&self, vr: u32, ty: Type) -> Result<Variable<S>, FmuError> {
        self.variable(vr)
            .filter(|v| v.group.ty == ty)
            .ok_or_else(|| FmuError::unknown_variable(&format!("{ty:?}"), vr))
    }

    /// Every variable in value-reference order.
    pub fn all(&self) -> impl Iterator<Item = Variable<S>> + '_ {
        (0..self.len() as u32).filter_map(|vr| self.variable(vr))
    }

    /// The variable by name (tests and tools).
    pub fn by_name(&self, name: &str) -> Option<Variable<S>> {
        self.all().find(|v| v.name() == name)
    }
}

/// The value reference of the independent variable `time` in FMI 3.0 (FMI 3.0 requires one
/// independent variable; FMI 2.0 has none in this table).
pub const TIME_VR: u32 = 0;

/// One FMI 3.0 variable: a group of the table, as an array of `len` elements (1 for scalars)
/// whose element `j` is the FMI 2.0 scalar `first_vr + j`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Array {
    /// The FMI 3.0 value reference (group position + 1; 0 is `time`).
    pub vr: u32,
    /// The FMI 2.0 value reference of element 0.
    pub first_vr: u32,
    /// Number of elements (1 for a scalar).
    pub len: usize,
    /// Base type.
    pub ty: Type,
    /// Name without index.
    pub name: &'static str,
    /// Whether it is an array (`<Dimension>` in the XML), even of one element.
    pub per_joint: bool,
}

impl<S> Table<S> {
    /// The FMI 3.0 variable with value reference `vr` (not [`TIME_VR`]): group `vr - 1`, its
    /// elements read from the group starts (O(1): an FMI 3.0 Get or Set looks every reference up
    /// twice, to count the values first; two bisections each were ~100 instructions).
    #[inline]
    pub fn array(&self, vr: u32) -> Option<Array> {
        let g = usize::try_from(vr.checked_sub(1)?).ok()?;
        let group = self.groups.get(g)?;
        let (&first, &end) = (self.starts.get(g)?, self.starts.get(g + 1)?);
        Some(Array {
            vr,
            first_vr: first,
            len: usize::try_from(end.checked_sub(first)?).ok()?,
            ty: group.ty,
            name: group.name,
            per_joint: group.per_joint,
        })
    }

    /// Every FMI 3.0 variable after `time`, in value-reference order.
    pub fn arrays(&self) -> impl Iterator<Item = Array> + '_ {
        (1..=self.groups.len() as u32).filter_map(|vr| self.array(vr))
    }

    /// The FMI 3.0 value reference of the array that holds FMI 2.0 scalar `vr2`.
    pub fn array_of(&self, vr2: u32) -> Option<u32> {
        let (g, _) = *self.lookup.get(vr2 as usize)?;
        Some(u32::from(g) + 1)
    }
}

impl<S: PartialEq> Table<S> {
    /// The 1-based index of the variable in `slot` at `joint`.
    pub fn index_of(&self, slot: &S, joint: usize) -> Option<usize> {
        self.all()
            .find(|v| v.group.slot == *slot && v.joint == joint)
            .map(|v| v.index())
    }
}

/// Declares `static $name: Table<$slot>` over the group array `$groups` with `$joints` joints.
#[macro_export]
macro_rules! variable_table {
    ($(#[$doc:meta])* $vis:vis static $name:ident: $slot:ty = $groups:expr, joints = $joints:expr;) => {
        $(#[$doc])*
        $vis static $name: $crate::description::Table<$slot> = {
            const TABLE_GROUPS: &[$crate::description::Group<$slot>] = &$groups;
            const TABLE_LEN: usize = $crate::description::count(TABLE_GROUPS, $joints);
            const TABLE_LOOKUP: [(u16, u16); TABLE_LEN] =
                $crate::description::lookup(TABLE_GROUPS, $joints);
            const TABLE_STARTS: [u32; TABLE_GROUPS.len() + 1] =
                $crate::description::starts(TABLE_GROUPS, $joints);
            $crate::description::Table::new(TABLE_GROUPS, &TABLE_LOOKUP, &TABLE_STARTS)
        };
    };
}

/// What a modelDescription says besides the variables.
pub struct ModelDescription<S: 'static> {
    /// `modelName` and `modelIdentifier`.
    pub model_identifier: &'static str,
    /// The `description` attribute.
    pub description: &'static str,
    /// The model's `version` attribute.
    pub version: &'static str,
    /// Declared units: name and `BaseUnit` exponents (e.g. `("rad/s", r#"s="-1" rad="1""#)`).
    pub units: &'static [(&'static str, &'static str)],
    /// `DefaultExperiment`: start, stop and step (s).
    pub default_experiment: [f64; 3],
    /// The variables.
    pub table: &'static Table<S>,
    /// 1-based indices of what an output depends on in ModelStructure/Outputs (the inputs; empty:
    /// no direct feedthrough).
    pub output_dependencies: fn(&Variable<S>) -> Vec<usize>,
    /// 1-based indices of what an output depends on in ModelStructure/InitialUnknowns (inputs and
    /// `initial="exact"` parameters).
    pub initial_dependencies: fn(&Variable<S>) -> Vec<usize>,
}

/// `{` + the first 16 bytes of SHA-256(`text`), as a UUID, `}`.
fn uuid_of(text: &str) -> String {
    let digest = Sha256::digest(text.as_bytes());
    let h: String = digest.iter().take(16).map(|b| format!("{b:02x}")).collect();
    format!(
        "{{{}-{}-{}-{}-{}}}",
        &h[0..8],
        &h[8..12],
        &h[12..16],
        &h[16..20],
        &h[20..32]
    )
}

/// `causality`, `variability` and the `initial` attribute (with its leading space) of a group;
/// the same in both versions (non-Real parameters are `fixed`).
fn attributes<S>(g: &Group<S>) -> (&'static str, &'static str, &'static str) {
    let (causality, variability, initial) = match g.role {
        Role::Input => ("input", "continuous", ""),
        Role::Output => ("output", "continuous", r#" initial="calculated""#),
        Role::Parameter => ("parameter", "fixed", r#" initial="exact""#),
        Role::Tunable => ("parameter", "tunable", r#" initial="exact""#),
    };
    let variability = if g.ty == Type::Real {
        variability
    } else {
        "fixed"
    };
    (causality, variability, initial)
}

/// Escapes text for an XML attribute or HTML: the workspace's one escaper.
pub use fmi_ffi::xml::escape;

/// The start value of a variable as the XML writes it: the table's, or one given at packaging
/// time (an FMU whose start values come from its `resources/`).
pub type Starts<'a, S> = &'a dyn Fn(&Variable<S>) -> Option<f64>;

impl<S> ModelDescription<S> {
    fn write(&self, guid: &str, starts: Starts<'_, S>) -> String {
        let id = self.model_identifier;
        let mut x = String::new();
        let w = &mut x;
        let _ = writeln!(w, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
        let _ = writeln!(
            w,
            r#"<fmiModelDescription fmiVersion="2.0" modelName="{id}" guid="{guid}" description="{}" author="exofmu" version="{}" generationTool="exofmu fmi_export" variableNamingConvention="structured" numberOfEventIndicators="0">"#,
            escape(self.description),
            self.version
        );
        let _ = writeln!(
            w,
            r#"  <CoSimulation modelIdentifier="{id}" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>"#
        );
        self.write_units_categories_experiment(w);
        let _ = writeln!(w, "  <ModelVariables>");
        for v in self.table.all() {
            let g = v.group;
            let (causality, variability, initial) = attributes(g);
            let _ = writeln!(
                w,
                r#"    <!-- {} --><ScalarVariable name="{}" valueReference="{}" causality="{causality}" variability="{variability}"{initial} description="{}">"#,
                v.index(),
                v.name(),
                v.vr,
                escape(g.description)
            );
            let tag = match g.ty {
                Type::Real => "Real",
                Type::Integer => "Integer",
                Type::Boolean => "Boolean",
            };
            let unit = g
                .unit
                .map(|u| format!(r#" unit="{}""#, escape(u)))
                .unwrap_or_default();
            let start = starts(&v)
                .map(|s| format!(r#" start="{}""#, v.format(s)))
                .unwrap_or_default();
            let _ = writeln!(w, "      <{tag}{unit}{start}/>\n    </ScalarVariable>");
        }
        let _ = writeln!(w, "  </ModelVariables>");
        let _ = writeln!(w, "  <ModelStructure>");
        for (section, dependencies) in [
            ("Outputs", self.output_dependencies),
            ("InitialUnknowns", self.initial_dependencies),
        ] {
            let _ = writeln!(w, "    <{section}>");
            for v in self.table.all().filter(|v| v.group.role == Role::Output) {
                let mut deps = dependencies(&v);
                deps.sort_unstable();
                let list: Vec<String> = deps.iter().map(|d| d.to_string()).collect();
                let kinds = vec!["dependent"; deps.len()].join(" ");
                let _ = writeln!(
                    w,
                    r#"      <Unknown index="{}" dependencies="{}" dependenciesKind="{kinds}"/>"#,
                    v.index(),
                    list.join(" ")
                );
            }
            let _ = writeln!(w, "    </{section}>");
        }
        let _ = writeln!(w, "  </ModelStructure>");
        let _ = writeln!(w, "</fmiModelDescription>");
        x
    }

    /// The FMI 3.0 description: the same table with each group as one variable (the joint
    /// vectors as arrays with `<Dimension start="n"/>`), `time` as the independent variable at
    /// value reference 0, and the ModelStructure's dependencies as FMI 3.0 value references.
    fn write3(&self, token: &str, starts: Starts<'_, S>) -> String {
        let id = self.model_identifier;
        let mut x = String::new();
        let w = &mut x;
        let _ = writeln!(w, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
        let _ = writeln!(
            w,
            r#"<fmiModelDescription fmiVersion="3.0" modelName="{id}" instantiationToken="{token}" description="{}" author="exofmu" version="{}" generationTool="exofmu fmi_export" variableNamingConvention="structured">"#,
            escape(self.description),
            self.version
        );
        let _ = writeln!(
            w,
            r#"  <CoSimulation modelIdentifier="{id}" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false" providesEvaluateDiscreteStates="false"/>"#
        );
        self.write_units_categories_experiment(w);
        let _ = writeln!(w, "  <ModelVariables>");
        let time_unit = if self.units.iter().any(|(u, _)| *u == "s") {
            r#" unit="s""#
        } else {
            ""
        };
        let _ = writeln!(
            w,
            r#"    <Float64 name="time" valueReference="{TIME_VR}" causality="independent" variability="continuous" description="Simulation time"{time_unit}/>"#
        );
        for a in self.table.arrays() {
            let Some(v) = self.table.variable(a.first_vr) else {
                continue;
            };
            let g = v.group;
            let (causality, variability, initial) = attributes(g);
            let tag = match g.ty {
                Type::Real => "Float64",
                Type::Integer => "Int32",
                Type::Boolean => "Boolean",
            };
            let unit = g
                .unit
                .map(|u| format!(r#" unit="{}""#, escape(u)))
                .unwrap_or_default();
            let start = self.array_starts(&a, starts);
            let start = if start.is_empty() {
                String::new()
            } else {
                format!(r#" start="{start}""#)
            };
            let head = format!(
                r#"    <{tag} name="{}" valueReference="{}" causality="{causality}" variability="{variability}"{initial} description="{}"{unit}{start}"#,
                a.name,
                a.vr,
                escape(g.description)
            );
            if a.per_joint {
                let _ = writeln!(
                    w,
                    "{head}>\n      <Dimension start=\"{}\"/>\n    </{tag}>",
                    a.len
                );
            } else {
                let _ = writeln!(w, "{head}/>");
            }
        }
        let _ = writeln!(w, "  </ModelVariables>");
        let _ = writeln!(w, "  <ModelStructure>");
        for (element, dependencies) in [
            ("Output", self.output_dependencies),
            ("InitialUnknown", self.initial_dependencies),
        ] {
            for a in self.table.arrays() {
                let Some(v) = self.table.variable(a.first_vr) else {
                    continue;
                };
                if v.group.role != Role::Output {
                    continue;
                }
                // An array depends on every array one of its elements depends on (FMI 3.0
                // dependencies name whole variables unless per-element dependencies are given).
                let mut deps: Vec<u32> = (a.first_vr..a.first_vr + a.len as u32)
                    .filter_map(|vr| self.table.variable(vr))
                    .flat_map(|e| dependencies(&e))
                    .filter_map(|index| self.table.array_of(index as u32 - 1))
                    .collect();
                deps.sort_unstable();
                deps.dedup();
                let list: Vec<String> = deps.iter().map(|d| d.to_string()).collect();
                let kinds = vec!["dependent"; deps.len()].join(" ");
                let _ = writeln!(
                    w,
                    r#"    <{element} valueReference="{}" dependencies="{}" dependenciesKind="{kinds}"/>"#,
                    a.vr,
                    list.join(" ")
                );
            }
        }
        let _ = writeln!(w, "  </ModelStructure>");
        let _ = writeln!(w, "</fmiModelDescription>");
        x
    }

    /// `<UnitDefinitions>`, `<LogCategories>` and `<DefaultExperiment>`: the same elements in both
    /// versions.
    fn write_units_categories_experiment(&self, w: &mut String) {
        let _ = writeln!(w, "  <UnitDefinitions>");
        for (name, base) in self.units {
            let _ = writeln!(
                w,
                r#"    <Unit name="{}"><BaseUnit {base}/></Unit>"#,
                escape(name)
            );
        }
        let _ = writeln!(w, "  </UnitDefinitions>");
        let _ = writeln!(w, "  <LogCategories>");
        for (name, description) in LOG_CATEGORIES {
            let _ = writeln!(
                w,
                r#"    <Category name="{name}" description="{}"/>"#,
                escape(description)
            );
        }
        let _ = writeln!(w, "  </LogCategories>");
        let [start, stop, step] = self.default_experiment;
        let _ = writeln!(
            w,
            r#"  <DefaultExperiment startTime="{start:?}" stopTime="{stop:?}" stepSize="{step:?}"/>"#
        );
    }

    /// The start values of the FMI 3.0 variable `a`'s elements as the XML writes them,
    /// space-separated (empty for an output).
    fn array_starts(&self, a: &Array, starts: Starts<'_, S>) -> String {
        let values: Vec<String> = (a.first_vr..a.first_vr + a.len as u32)
            .filter_map(|vr| self.table.variable(vr))
            .filter_map(|e| starts(&e).map(|s| e.format(s)))
            .collect();
        values.join(" ")
    }

    /// The FMI 3.0 `instantiationToken`: made like [`Self::guid`] from the FMI 3.0 description.
    pub fn instantiation_token(&self) -> String {
        self.instantiation_token_with_starts(&Variable::start)
    }

    /// The complete FMI 3.0 `modelDescription.xml`.
    pub fn xml3(&self) -> String {
        self.xml3_with_starts(&Variable::start)
    }

    /// [`Self::instantiation_token`] of the description with the start values `starts`.
    pub fn instantiation_token_with_starts(&self, starts: Starts<'_, S>) -> String {
        uuid_of(&self.write3("", starts))
    }

    /// [`Self::xml3`] with the start values `starts`.
    pub fn xml3_with_starts(&self, starts: Starts<'_, S>) -> String {
        self.write3(&self.instantiation_token_with_starts(starts), starts)
    }

    /// The GUID: `{` + the first 16 bytes of SHA-256(description with an empty GUID), as a UUID, `}`.
    pub fn guid(&self) -> String {
        self.guid_with_starts(&Variable::start)
    }

    /// The complete `modelDescription.xml`.
    pub fn xml(&self) -> String {
        self.xml_with_starts(&Variable::start)
    }

    /// [`Self::guid`] of the description with the start values `starts`.
    pub fn guid_with_starts(&self, starts: Starts<'_, S>) -> String {
        uuid_of(&self.write("", starts))
    }

    /// [`Self::xml`] with the start values `starts`.
    pub fn xml_with_starts(&self, starts: Starts<'_, S>) -> String {
        self.write(&self.guid_with_starts(starts), starts)
    }

    /// The rows of the documentation's variable table (name, value reference, causality, unit,
    /// start, description), one `<tr>` per variable.
    pub fn variable_rows_html(&self) -> String {
        self.variable_rows_html_with_starts(&Variable::start)
    }

    /// [`Self::variable_rows_html`] with the start values `starts`.
    pub fn variable_rows_html_with_starts(&self, starts: Starts<'_, S>) -> String {
        let mut rows = String::new();
        for v in self.table.all() {
            let g = v.group;
            let role = role_text(g.role);
            let start = starts(&v).map(|s| v.format(s)).unwrap_or_default();
            let _ = writeln!(
                rows,
                "<tr><td><code>{}</code></td><td>{}</td><td>{role}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
                v.name(),
                v.vr,
                escape(g.unit.unwrap_or("")),
                start,
                escape(g.description)
            );
        }
        rows
    }

    /// The rows of an FMI 3.0 archive's variable table: `time`, then one `<tr>` per FMI 3.0
    /// variable (a joint vector is one array, its start values space-separated), with the FMI 3.0
    /// value references.
    pub fn variable_rows_html3_with_starts(&self, starts: Starts<'_, S>) -> String {
        let mut rows = format!(
            "<tr><td><code>time</code></td><td>{TIME_VR}</td><td>independent</td><td>s</td><td></td><td>Simulation time</td></tr>\n"
        );
        for a in self.table.arrays() {
            let Some(v) = self.table.variable(a.first_vr) else {
                continue;
            };
            let g = v.group;
            let name = if a.per_joint {
                format!("<code>{}</code> (array of {})", a.name, a.len)
            } else {
                format!("<code>{}</code>", a.name)
            };
            let _ = writeln!(
                rows,
                "<tr><td>{name}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
                a.vr,
                role_text(g.role),
                escape(g.unit.unwrap_or("")),
                self.array_starts(&a, starts),
                escape(g.description)
            );
        }
        rows
    }
}

/// A role as the documentation's causality column writes it.
fn role_text(role: Role) -> &'static str {
    match role {
        Role::Input => "input",
        Role::Output => "output",
        Role::Parameter => "parameter (fixed)",
        Role::Tunable => "parameter (tunable)",
    }
}

/// `<table>` of every variable, for `documentation/index.html`.
pub const VARIABLE_TABLE_HEADER: &str = r#"<table border="1" cellspacing="0" cellpadding="3">
<tr><th>name</th><th>value reference</th><th>causality</th><th>unit</th><th>start</th><th>description</th></tr>"#;

/// Keeps the time on the host's grid (fmi.md §d.9): while the host repeats one step size from the
/// FMU's own time, the time is anchor + count·h, bit-identical to a fixed-step host's k·h, instead
/// of the running sum t + h, which rounds differently every few steps; otherwise t + h.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Grid {
    /// Where the current run of equal steps started (s).
    pub anchor_s: f64,
    /// Its step (s).
    pub step_s: f64,
    /// Steps taken in the run.
    pub count: u64,
}

impl Grid {
    /// The time after a step of `step_s` from `current_time_s`, given the model time `time_s`.
    pub fn advance(&mut self, time_s: f64, current_time_s: f64, step_s: f64) -> f64 {
        if self.count > 0 && self.step_s.to_bits() == step_s.to_bits() && current_time_s == time_s {
            self.count += 1;
        } else {
            *self = Grid {
                anchor_s: current_time_s,
                step_s,
                count: 1,
            };
        }
        self.anchor_s + self.count as f64 * self.step_s
    }

    /// Writes the three fields.
    pub fn serialize(&self, w: &mut crate::StateWriter) {
        w.f64(self.anchor_s);
        w.f64(self.step_s);
        w.u64(self.count);
    }

    /// Reads what [`Grid::serialize`] wrote.
    pub fn deserialize(r: &mut crate::StateReader<'_>) -> Result<Self, String> {
        Ok(Self {
            anchor_s: r.f64()?,
            step_s: r.f64()?,
            count: r.u64()?,
        })
    }
}

/// Compares a generated description with the checked-in golden file at `path` (rewriting it first
/// when the environment has `BLESS`), and panics with the instruction if they differ. For tests.
#[allow(clippy::missing_panics_doc)]
pub fn check_golden(path: &str, generated: &str) {
    if std::env::var_os("BLESS").is_some() {
        if let Err(e) = std::fs::write(path, generated) {
            panic!("writing {path}: {e}");
        }
    }
    let golden = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("reading {path}: {e}"));
    assert!(
        golden == generated,
        "{path} differs from the generated description; rerun with BLESS=1 and review the diff"
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    crate::variable_table! {
        static MIXED: u8 = [
            Group::parameter("a", Type::Real, None, crate::start_fn!(1.0), 0, "scalar"),
            Group::joints("q", Role::Input, "rad", None, 1, "per joint"),
            Group::joints("qd", Role::Input, "rad/s", None, 2, "per joint"),
            Group::parameter("n", Type::Integer, None, crate::start_fn!(2.0), 3, "scalar"),
            Group::joints("tau", Role::Output, "N.m", None, 4, "per joint"),
        ], joints = 3;
    }

    /// Each FMI 3.0 variable from the group starts against its scalars found one by one: the
    /// first value reference and the count of the group's lookup entries.
    #[test]
    fn arrays_are_the_groups_scalars() {
        assert_eq!(MIXED.len(), 1 + 3 + 3 + 1 + 3);
        for vr in 1..=5u32 {
            let a = MIXED.array(vr).unwrap();
            let scalars: Vec<Variable<u8>> = MIXED
                .all()
                .filter(|v| MIXED.array_of(v.vr) == Some(vr))
                .collect();
            assert_eq!(a.first_vr, scalars[0].vr, "{vr}");
            assert_eq!(a.len, scalars.len(), "{vr}");
            assert!(scalars
                .iter()
                .all(|v| v.group.name == a.name && v.group.ty == a.ty));
            assert!(scalars.windows(2).all(|w| w[1].vr == w[0].vr + 1));
        }
        assert_eq!(MIXED.array(TIME_VR), None);
        assert_eq!(MIXED.array(6), None);
        assert_eq!(MIXED.arrays().count(), 5);
    }
}
