//! How the master couples the FMUs of a system: the algorithm and whether input derivatives
//! pass, as one value that studies and campaigns name.

use crate::{Algorithm, System};

/// How the master couples the FMUs of a system: its algorithm and whether it passes input
/// derivatives. The default, Jacobi with held inputs, is what libcosim, Ecos and fmpy do.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
pub struct Coupling {
    /// Gauss-Seidel (components one after the other, in connection order) instead of Jacobi.
    pub gauss_seidel: bool,
    /// Pass first time derivatives where both ends of a connection take them.
    pub input_derivatives: bool,
}

impl Coupling {
    /// Every combination, the default first.
    pub const ALL: [Coupling; 4] = [
        Coupling { gauss_seidel: false, input_derivatives: false },
        Coupling { gauss_seidel: true, input_derivatives: false },
        Coupling { gauss_seidel: false, input_derivatives: true },
        Coupling { gauss_seidel: true, input_derivatives: true },
    ];

    /// A fresh instance of the master's algorithm.
    pub fn algorithm(self) -> Box<dyn Algorithm> {
        if self.gauss_seidel { crate::GaussSeidel::boxed() } else { crate::Jacobi::boxed() }
    }

    /// For reports: "Jacobi", "Gauss-Seidel + derivatives".
    pub fn name(self) -> String {
        let algorithm = if self.gauss_seidel { "Gauss-Seidel" } else { "Jacobi" };
        if self.input_derivatives { format!("{algorithm} + derivatives") } else { algorithm.to_string() }
    }

    /// For file names: "jacobi", "gs-d".
    pub fn tag(self) -> String {
        format!("{}{}", if self.gauss_seidel { "gs" } else { "jacobi" }, if self.input_derivatives { "-d" } else { "" })
    }

    /// Prepares `system` for a run: derivatives passed or not.
    pub fn apply(self, system: &mut System) {
        system.input_derivatives = self.input_derivatives;
    }
}
