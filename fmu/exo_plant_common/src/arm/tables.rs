//! The arm plant's variables for each joint count: [`ARM_COMMON`] and `rk4_substeps`.

use crate::variables::{groups_on, rk4_substeps, Slot, ARM_COMMON, N_COMMON};
use exo_model::MAX_JOINTS;
use fmi_export::description::{Group, Table};

const GROUPS: [Group<Slot>; N_COMMON + 1] = groups_on(ARM_COMMON, [rk4_substeps(Slot::Engine(0))]);

macro_rules! tables {
    ($($name:ident = $n:literal),*) => {
        $(fmi_export::variable_table! {
            /// The arm plant's variables for this joint count.
            static $name: Slot = GROUPS, joints = $n;
        })*

        /// The table for N joints (1 to [`MAX_JOINTS`], checked when the caller is compiled).
        pub fn table_for<const N: usize>() -> &'static Table<Slot> {
            const { assert!(N >= 1 && N <= MAX_JOINTS, "1 to MAX_JOINTS joints") };
            match N {
                $($n => &$name,)*
                // Unreachable after the assertion.
                _ => &J1,
            }
        }
    };
}

tables!(J1 = 1, J2 = 2, J3 = 3, J4 = 4, J5 = 5, J6 = 6, J7 = 7);

const _: () = assert!(MAX_JOINTS == 7, "one table per joint count 1..=MAX_JOINTS");
