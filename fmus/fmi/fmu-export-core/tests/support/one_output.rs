//! The variables of the export layers' smallest test models: one Real (Float64) output `y`,
//! value reference 0, shared by the tests of both ABIs (`#[path]`-included, as they may not
//! depend on each other's test code).

/// Defines `Vars`, with the model identifier, GUID (instantiation token) and log categories given.
macro_rules! one_output_variables {
    ($identifier:literal, $guid:literal, [$($category:literal),*]) => {
        #[derive(Default, Clone, serde::Serialize, serde::Deserialize)]
        pub(crate) struct Vars {
            y: f64,
        }

        impl Vars {
            /// The GUID (instantiation token).
            #[allow(dead_code)]
            pub const GUID: &'static str = $guid;
            /// Every variable, by value reference.
            #[allow(dead_code)]
            pub const TABLE: &'static [fmu_export_core::VariableInfo] = &[fmu_export_core::VariableInfo {
                name: ::std::borrow::Cow::Borrowed("y"),
                value_reference: 0,
                base_type: fmu_export_core::BaseType::Real,
                causality: fmu_export_core::Causality::Output,
                variability: fmu_export_core::Variability::Continuous,
                initial: None,
                min: f64::NEG_INFINITY,
                max: f64::INFINITY,
                fmi3: fmu_export_core::Fmi3Role::Same,
            }];
        }

        static INTERFACE: fmu_export_core::Interface = fmu_export_core::Interface {
            model_identifier: ::std::borrow::Cow::Borrowed($identifier),
            guid: ::std::borrow::Cow::Borrowed(Vars::GUID),
            table: ::std::borrow::Cow::Borrowed(Vars::TABLE),
            log_categories: ::std::borrow::Cow::Borrowed(&[$(::std::borrow::Cow::Borrowed($category)),*]),
            can_interpolate_inputs: false,
            max_output_derivative_order: 0,
        };

        impl fmu_export_core::Variables for Vars {
            fn interface(&self) -> &fmu_export_core::Interface {
                &INTERFACE
            }
            fn instantiate(_: fmu_export_core::Resources) -> Result<Self, fmu_export_core::ModelError> {
                Ok(Self::default())
            }
            fn get_real(&self, _: u32) -> f64 {
                self.y
            }
            fn set_real(&mut self, _: u32, v: f64) {
                self.y = v
            }
            fn get_integer(&self, _: u32) -> i32 {
                unreachable!()
            }
            fn set_integer(&mut self, _: u32, _: i32) {}
            fn get_boolean(&self, _: u32) -> bool {
                unreachable!()
            }
            fn set_boolean(&mut self, _: u32, _: bool) {}
            fn get_string(&self, _: u32) -> &str {
                unreachable!()
            }
            fn set_string(&mut self, _: u32, _: String) {}
        }
    };
}
