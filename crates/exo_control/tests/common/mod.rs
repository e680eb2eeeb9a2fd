//! Fixtures shared by the newer integration tests: Table 1's gains, the FTDO of section 4.1 and the
//! paper's arm.

#![allow(clippy::unwrap_used, dead_code)]

use exo_control::{FtdoGains, NtsmcGains};
use exo_model::{PaperArm, PaperConstants};

/// Table 1's NTSMC gains.
pub fn table1() -> NtsmcGains {
    NtsmcGains {
        m1: 5,
        n1: 3,
        m2: 7,
        n2: 5,
        m3: 9,
        n3: 5,
        a: 20.0,
        b: 20.0,
        eta: 0.01,
        k1: 1.0,
    }
}

/// The FTDO gains of scenario 4.1.
pub fn ftdo_41() -> FtdoGains {
    FtdoGains {
        lambda1: 20.0,
        lambda2: 30.0,
        p: 1.5,
        g: 20.0,
    }
}

/// The paper's arm with its constants file.
pub fn paper_arm() -> PaperArm {
    let path = format!(
        "{}/../../models/constants/paper.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    PaperArm::new(&PaperConstants::from_toml_str(&std::fs::read_to_string(path).unwrap()).unwrap())
}
