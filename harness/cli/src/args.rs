//! The command line: every command, its arguments and how each is checked, as clap parses them.
//! Units at this edge are the ones people write (urad, urad/s); `urad` turns them into SI.

use clap::{Parser, Subcommand};
use master::Setting;
use std::path::PathBuf;
use studies::design::{Choice, JitterMode, PaperController, ScanModel};

#[derive(Parser)]
#[command(name = "lisa-acq", version, about = "Spatial acquisition of LISA's optical links with in-field pointing")]
pub(crate) struct Cli {
    #[command(subcommand)]
    pub(crate) command: Command,
    /// With an error, also print where in lisa-acq it arose (a backtrace; also
    /// LISA_ACQ_BACKTRACE=1)
    #[arg(short, long, global = true)]
    pub(crate) verbose: bool,
}

#[derive(Subcommand)]
pub(crate) enum Command {
    /// Build the model cdylibs for the manylinux2014 floor and pack them into FMI 2.0 and FMI 3.0
    /// .fmu archives, with the acquisition systems as .ssp and as containers
    Package {
        /// Directory to write the FMI 2.0 .fmu and .ssp files to [default: target/fmu]
        #[arg(long)]
        out: Option<PathBuf>,
        /// Directory to write the FMI 3.0 .fmu and .ssp files to [default: target/fmu3, or OUT/fmi3
        /// when --out is given, so that packing elsewhere never replaces target/fmu3]
        #[arg(long)]
        out3: Option<PathBuf>,
        /// Pack the lib*.so files of this directory as they are, instead of building the
        /// portable (manylinux2014, glibc 2.17) libraries in target/portable
        #[arg(long, conflicts_with = "native")]
        lib_dir: Option<PathBuf>,
        /// Pack the native libraries next to this executable (they need this machine's glibc)
        #[arg(long)]
        native: bool,
    },
    /// Platform jitter of the attitude controllers: RMS, PSD, auto-correlation widths, Fig. 2
    Jitter {
        /// Controller to analyse [default: both]
        #[arg(long, value_parser = choice::<PaperController>())]
        controller: Option<PaperController>,
        /// Length of the simulated series [s]
        #[arg(long, default_value_t = 20000.0, value_parser = number("duration"), allow_negative_numbers = true)]
        duration: f64,
        /// Seed of the noise realisation
        #[arg(long, default_value_t = 1)]
        seed: i32,
        /// Directory for the plot [default: target/figures]
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Run the complete two-way acquisition of every arm of a system and print its timeline
    Run {
        /// System (.ssp or .ssd) [default: target/fmu/constellation.ssp]
        system: Option<PathBuf>,
        /// Override a parameter: component.variable=value (SI units; a String's text in double
        /// quotes), repeatable
        #[arg(long = "set", value_name = "COMPONENT.VARIABLE=VALUE", value_parser = setting)]
        settings: Vec<Setting>,
        /// Seed of the receiver positions (drawn from the pointing uncertainty) and of all noise
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Run the system as its file says: no drawn positions and seeds, no designed track width
        #[arg(long)]
        as_written: bool,
        /// RMS jitter sigma_n the track width is designed for [urad]
        #[arg(long, default_value_t = 0.7, value_parser = number("sigma_n"), allow_negative_numbers = true)]
        sigma_n: f64,
        #[command(flatten)]
        master: MasterArgs,
        /// CSV trace of every output [default: target/run/trace.csv]
        #[arg(long)]
        trace: Option<PathBuf>,
        /// Interval between trace rows [s]
        #[arg(long, default_value_t = 0.01, value_parser = number("trace_interval"), allow_negative_numbers = true)]
        trace_interval: f64,
        /// Plot of the scans with the receivers and the detection points [default: target/figures/run.svg]
        #[arg(long)]
        plot: Option<PathBuf>,
        /// JSON summary of the geometry and timeline of every arm
        #[arg(long)]
        summary: Option<PathBuf>,
        /// The system as this run configures it (drawn positions and seeds, designed track width,
        /// the --set values, the step), as an .ssp that any SSP master runs the same way
        #[arg(long, value_name = "FILE.ssp")]
        write_system: Option<PathBuf>,
    },
    /// Pack any system the master runs as one Co-Simulation FMU that steps its components at the
    /// system's own step inside each step of its host
    Container {
        /// An .ssp, or an .ssd with its FMUs
        system: PathBuf,
        /// The container to write (.fmu)
        #[arg(long)]
        out: PathBuf,
        /// FMI version of the container
        #[arg(long, value_parser = ["2", "3"], default_value = "2")]
        fmi_version: String,
        /// Its model identifier, the name of its binary [default: the system's name]
        #[arg(long)]
        model_identifier: Option<String>,
        /// Bind a parameter or input start value: component.variable=value, repeatable
        #[arg(long = "set", value_name = "COMPONENT.VARIABLE=VALUE", value_parser = setting)]
        settings: Vec<Setting>,
        /// Master algorithm inside the container
        #[arg(long, value_enum, default_value_t = AlgorithmChoice::Jacobi)]
        algorithm: AlgorithmChoice,
        /// Pass first time derivatives along the connections whose FMUs take them
        #[arg(long)]
        input_derivatives: bool,
        /// The inner communication step [s] [default: the system's]
        #[arg(long, value_parser = number("step"), allow_negative_numbers = true)]
        step: Option<f64>,
        /// Directory to take FMUs from that a system names but does not hold
        #[arg(long)]
        fmu_dir: Option<PathBuf>,
        /// Refuse a component whose model description breaks any rule of its standard
        #[arg(long)]
        strict: bool,
        /// Directory holding the container's binary, liblisa_acq_container.so [default: the newer
        /// of the portable build's, target/portable/..., where `lisa-acq package` made it, and the
        /// one next to this executable]
        #[arg(long)]
        lib_dir: Option<PathBuf>,
    },
    /// Simulate any FMI 2.0 or FMI 3.0 Co-Simulation FMU or SSP system with the fixed-step master
    /// and trace its outputs
    Simulate {
        /// An .fmu, .ssp or .ssd
        path: PathBuf,
        /// Set a parameter or input start value: component.variable=value (a String's text in
        /// double quotes), repeatable
        #[arg(long = "set", value_name = "COMPONENT.VARIABLE=VALUE", value_parser = setting)]
        settings: Vec<Setting>,
        #[command(flatten)]
        master: MasterArgs,
        /// CSV trace of every output
        #[arg(long)]
        trace: PathBuf,
        /// Interval between trace rows [s] [default: every step]
        #[arg(long, value_parser = number("trace_interval"), allow_negative_numbers = true)]
        trace_interval: Option<f64>,
        /// Read each trace row after the inputs of its point are set, as Ecos does, so that outputs
        /// with direct feedthrough show their value for those inputs [default: as the step left
        /// them, as libcosim and fmpy do]
        #[arg(long)]
        trace_after_inputs: bool,
        /// Stop once this Boolean output is true (repeat: once all are)
        #[arg(long, value_name = "COMPONENT.VARIABLE")]
        stop_when: Vec<String>,
    },
    /// The scan design found by the exact model: per speed the track width of least T_ms whose
    /// exact P_fail's upper bound stays at or below the target (robust: at every jitter of the
    /// uncertainty set), beside the nominal design and the paper's analytic one
    Design {
        /// Only this controller [default: both]
        #[arg(long, value_parser = choice::<PaperController>())]
        controller: Option<PaperController>,
        /// The allowed P_fail
        #[arg(long, default_value_t = acquisition::analytic::DESIGN_P_FAIL, value_parser = number("p_fail"), allow_negative_numbers = true)]
        p_fail: f64,
        /// Two-sided level of the Clopper-Pearson interval whose upper bound must stay at or below the target
        #[arg(long, default_value_t = 0.95, value_parser = number("confidence_level"), allow_negative_numbers = true)]
        confidence_level: f64,
        /// Scan speeds gamma [urad/s] [default: 1,3,6,10,30,100,200; with --quick 30,200]
        #[arg(long, value_delimiter = ',', value_parser = number("speeds"), allow_negative_numbers = true)]
        speeds: Vec<f64>,
        #[command(flatten)]
        region: RegionArgs,
        /// How the platform jitter enters: platform, or none (then the design approaches 2 R_d)
        #[arg(long, value_parser = choice::<JitterMode>(), default_value = "platform")]
        jitter: JitterMode,
        /// Small sample sizes and two speeds, for CI
        #[arg(long)]
        quick: bool,
        /// Leave out the sensitivity of every speed's design (seven parameters at -10 % and +10 %,
        /// and the hard-sphere camera) and the model uncertainty of the design to fly
        #[arg(long)]
        no_sensitivity: bool,
        /// Allow a width only where P_fail stays within the target across the uncertainty set
        /// (the default)
        #[arg(long, conflicts_with = "nominal")]
        robust: bool,
        /// Trust the modelled jitter: allow a width where P_fail stays within the target at the
        /// nominal jitter alone
        #[arg(long)]
        nominal: bool,
        /// The robust set's factors on sigma_n, LOW,HIGH (the corners of the box are checked)
        #[arg(long, value_delimiter = ',', default_value = "0.5,1.5", value_parser = number("sigma_n_range"), allow_negative_numbers = true)]
        sigma_n_range: Vec<f64>,
        /// The robust set's factors on the jitter's correlation times (the controller's
        /// bandwidth slowed or sped up), LOW,HIGH
        #[arg(long, value_delimiter = ',', default_value = "0.5,2", value_parser = number("tau_range"), allow_negative_numbers = true)]
        tau_range: Vec<f64>,
        /// Leave the no-jitter limit out of the robust set (then gap-filling widths, D_t > 2 R_d,
        /// may be allowed)
        #[arg(long)]
        exclude_no_jitter: bool,
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Worker threads [default: all cores]
        #[arg(long, value_parser = clap::value_parser!(u64).range(1..=1024))]
        threads: Option<u64>,
        /// Directory for the report, the plots, design.json and the campaigns [default: target/design]
        #[arg(long)]
        out: Option<PathBuf>,
        /// Single-scan system [default: target/fmu/single_scan.ssp]
        #[arg(long)]
        system: Option<PathBuf>,
    },
    /// Analytical acquisition models: P_fail, T_1s, T_uc, T_ms and its optimum, gamma_-/gamma_+, arm times
    Analytic {
        /// Attitude controller, for sigma_n and the jitter's correlation widths
        #[arg(long, value_parser = choice::<PaperController>(), default_value = "low")]
        controller: PaperController,
        /// Scan speed gamma [urad/s]
        #[arg(long, default_value_t = 6.0, value_parser = number("speed"), allow_negative_numbers = true)]
        speed: f64,
        /// RMS jitter sigma_n [urad] [default: the paper's 0.7 or 1.4 for the controller]
        #[arg(long, value_parser = number("sigma_n"), allow_negative_numbers = true)]
        sigma_n: Option<f64>,
        /// Track width D_t [urad] [default: the width for an analytical P_fail of 4.55 %]
        #[arg(long, value_parser = number("track_width"), allow_negative_numbers = true)]
        track_width: Option<f64>,
        /// Radius of detection R_d [urad] [default: from the camera and link defaults at this speed]
        #[arg(long, value_parser = number("rd"), allow_negative_numbers = true)]
        rd: Option<f64>,
        #[command(flatten)]
        region: RegionArgs,
        /// Arms acquired in parallel
        #[arg(long, default_value_t = 3, value_parser = clap::value_parser!(u32).range(1..=1000))]
        arms: u32,
    },
    /// Single-scan Monte Carlo campaign of the failure probability (Hard Sphere Model or exact, through the FMUs)
    Mc {
        /// The model of the scan
        #[arg(value_parser = choice::<ScanModel>())]
        model: ScanModel,
        #[arg(long, value_parser = choice::<PaperController>(), default_value = "low")]
        controller: PaperController,
        /// Scan speed gamma [urad/s]
        #[arg(long, default_value_t = 6.0, value_parser = number("speed"), allow_negative_numbers = true)]
        speed: f64,
        /// Track width D_t [urad] [default: the width for an analytical P_fail of 4.55 %]
        #[arg(long, value_parser = number("track_width"), allow_negative_numbers = true)]
        track_width: Option<f64>,
        #[command(flatten)]
        region: RegionArgs,
        /// How the platform jitter enters
        #[arg(long, value_parser = choice::<JitterMode>(), default_value = "platform")]
        jitter: JitterMode,
        #[arg(long, default_value_t = 1000, value_parser = clap::value_parser!(u64).range(1..=campaign::MAX_RUNS))]
        runs: u64,
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Worker threads [default: all cores]
        #[arg(long, value_parser = clap::value_parser!(u64).range(1..=1024))]
        threads: Option<u64>,
        /// Results file (JSON lines; an interrupted campaign resumes from it) [default: target/mc/MODEL-SETTINGS.jsonl]
        #[arg(long)]
        results: Option<PathBuf>,
        /// System for the exact model [default: target/fmu/single_scan.ssp]
        #[arg(long)]
        system: Option<PathBuf>,
        /// Exact model: the base step (half a camera window) throughout, as a master that ignores
        /// the FMUs' hints steps, instead of long steps wherever the beam cannot come near the
        /// receiver
        #[arg(long)]
        base_steps: bool,
    },
    /// Regenerate the paper's Figs. 2-7 and a report with the paper's numbers beside ours
    Reproduce {
        /// Only these figures (repeatable) [default: all]
        #[arg(long = "figure", value_parser = figure)]
        figures: Vec<u32>,
        /// Monte Carlo runs per point [default: the paper's sample sizes, or CI-sized with --quick]
        #[arg(long, value_parser = clap::value_parser!(u64).range(1..))]
        runs: Option<u64>,
        /// Small grids and sample sizes, for CI
        #[arg(long)]
        quick: bool,
        /// Directory for the plots, the report and the campaign results [default: target/reproduce]
        #[arg(long)]
        out: Option<PathBuf>,
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Worker threads [default: all cores]
        #[arg(long, value_parser = clap::value_parser!(u64).range(1..=1024))]
        threads: Option<u64>,
    },
    /// Radius of detection and track widths against scan speed (Fig. 3)
    Rd {
        /// RMS jitter levels sigma_n for the track-width curves [urad]
        #[arg(long, value_delimiter = ',', default_values_t = [0.7, 1.4], value_parser = number("sigma"), allow_negative_numbers = true)]
        sigma: Vec<f64>,
        /// Path of the beam during one window, gamma * t_int [urad]
        #[arg(long, default_value_t = 1.0, value_parser = number("window_path"), allow_negative_numbers = true)]
        window_path: f64,
        /// Tabulate only these scan speeds [urad/s] instead of the Fig. 3 range (no plot)
        #[arg(long, value_delimiter = ',', value_parser = number("at"), allow_negative_numbers = true)]
        at: Vec<f64>,
        /// Directory for the plot [default: target/figures]
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Speed comparisons run side by side (ratios): jitter output, light-time wait, HSM vs exact
    Bench {
        /// models: the model comparisons; master: the master's cost per FMU step beside libcosim
        /// and fmpy (needs a C compiler and a Python with fmpy and libcosimpy); containers: the
        /// arm's container stepped at 100 ms against its system at 2.5 ms; logging: the peak
        /// memory of a run of an FMU that logs every step (a C compiler and fmpy's headers);
        /// campaigns: runs/s
        /// of every single-scan model at 0.2, 6, 30 and 200 urad/s, long against base steps, one
        /// against two threads, and the peak memory of campaigns of 1e4 and 1e5 runs
        #[arg(value_enum, default_value_t = BenchChoice::All)]
        what: BenchChoice,
        /// Alternating rounds per model comparison
        #[arg(long, default_value_t = 15, value_parser = clap::value_parser!(u64).range(1..=10_000))]
        rounds: u64,
        /// Alternating rounds of the master and container comparisons
        #[arg(long, default_value_t = 3, value_parser = clap::value_parser!(u64).range(1..=1000))]
        master_rounds: u64,
        /// Pass-through FMUs in the master comparison's chain
        #[arg(long, default_value_t = 8, value_parser = clap::value_parser!(u64).range(2..=1000))]
        components: u64,
        /// Simulated time of the master comparison [s] (fmpy's Python loop runs a tenth of it)
        #[arg(long, default_value_t = 200.0, value_parser = number("seconds"))]
        seconds: f64,
        /// Communication step of the master comparison [s], a whole number of nanoseconds
        #[arg(long, default_value_t = 1e-3, value_parser = number("step"), allow_negative_numbers = true)]
        step: f64,
        /// Python with fmpy and libcosimpy for the master comparison
        #[arg(long, default_value = "target/test-venv/bin/python")]
        python: PathBuf,
        /// Time only lisa-acq in the master comparison, not libcosim and fmpy (the Python still
        /// gives fmpy's FMI headers): a quick look at the master's own cost
        #[arg(long)]
        no_peers: bool,
        /// Runs of the campaign comparison, as a multiple of its defaults
        #[arg(long, default_value_t = 1.0, value_parser = number("scale"), allow_negative_numbers = true)]
        scale: f64,
    },
    /// The acquisition against the communication step (1 to 200 ms, Jacobi and Gauss-Seidel):
    /// docs/step-size.md, its plot and data
    Steps {
        /// Directory for step-size.md, .svg and .json
        #[arg(long, default_value = "docs")]
        out: PathBuf,
        /// Directory for the resumable campaign results
        #[arg(long, default_value = "target/step-study")]
        campaigns: PathBuf,
        /// Full arm acquisitions per step and algorithm
        #[arg(long, default_value_t = 20, value_parser = clap::value_parser!(u64).range(1..=100_000))]
        arm_runs: u64,
        /// Acquisitions of the open arm (ArmOpen.fmu in a host stepping its attitudes at 100 ms),
        /// and of the closed arm at 2.5 ms beside it
        #[arg(long, default_value_t = 200, value_parser = clap::value_parser!(u64).range(1..=100_000))]
        open_arm_runs: u64,
        /// Full constellation acquisitions per step and algorithm
        #[arg(long, default_value_t = 8, value_parser = clap::value_parser!(u64).range(1..=100_000))]
        constellation_runs: u64,
        /// Single scans per speed and step
        #[arg(long, default_value_t = 2000, value_parser = clap::value_parser!(u64).range(1..=10_000_000))]
        scan_runs: u64,
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Worker threads [default: all cores]
        #[arg(long, value_parser = clap::value_parser!(u64).range(1..=1024))]
        threads: Option<u64>,
    },
    /// Render a report's Markdown (report.md of reproduce) as one HTML page with its SVG figures inline
    Html {
        /// The Markdown file; the figures it names are read beside it
        report: PathBuf,
        /// The page to write [default: the report's name with .html]
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Write the SSP system descriptions of systems/ (arm, constellation, single scan)
    Systems {
        /// Directory to write the .ssd files to
        #[arg(long, default_value = "systems")]
        out: PathBuf,
    },
    /// Print the link budget and far-field figures of the FarFieldLink FMU beside the paper's
    Link {
        /// Directory holding the built lib*.so files [default: the directory of this executable]
        #[arg(long)]
        lib_dir: Option<PathBuf>,
    },
}

/// An angle [urad] or a speed [urad/s] as the command line takes it, in SI [rad], [rad/s].
pub(crate) fn urad(x: f64) -> f64 {
    x * units::URAD
}

/// The default number of worker threads: one per core.
pub(crate) fn all_cores() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}

/// The value parser of the number option `name`: its range is the one of
/// `studies::options::NUMBERS`, which Python checks too.
pub(crate) fn number(name: &'static str) -> impl Fn(&str) -> Result<f64, String> + Clone + Send + Sync + 'static {
    move |text| studies::options::parse(name, text).map_err(|e| e.why)
}

/// The figures `reproduce` makes: 2 to 7, and 8 for the constellation times.
pub(crate) fn figure(text: &str) -> Result<u32, String> {
    match text.parse::<u32>() {
        Ok(n) if (2..=8).contains(&n) => Ok(n),
        Ok(n) => Err(format!("figure {n} is not one of 2 to 7, or 8 (the constellation times)")),
        Err(e) => Err(e.to_string()),
    }
}

/// The scan region of a single-scan study.
#[derive(clap::Args)]
pub(crate) struct RegionArgs {
    /// Pointing uncertainty sigma_uc [urad]
    #[arg(long, default_value_t = studies::design::sigma_uc() / units::URAD, value_parser = number("sigma_uc"), allow_negative_numbers = true)]
    pub(crate) sigma_uc: f64,
    /// Scan region R_uc = F sigma_uc
    #[arg(long, default_value_t = studies::design::confidence(), value_parser = number("confidence"), allow_negative_numbers = true)]
    pub(crate) confidence: f64,
}

/// How the master steps a system.
#[derive(clap::Args)]
pub(crate) struct MasterArgs {
    /// Master algorithm
    #[arg(long, value_enum, default_value_t = AlgorithmChoice::Jacobi)]
    pub(crate) algorithm: AlgorithmChoice,
    /// Pass first time derivatives along the connections whose FMUs take them
    /// (fmi2GetRealOutputDerivatives into fmi2SetRealInputDerivatives); off, as in libcosim and
    /// Ecos, so that the same file gives the same answer there
    #[arg(long)]
    pub(crate) input_derivatives: bool,
    /// Communication step [s], a whole number of nanoseconds [default: the file's]
    #[arg(long, value_parser = number("step"), allow_negative_numbers = true)]
    pub(crate) step: Option<f64>,
    /// Stop time [s] [default: the file's]
    #[arg(long, value_parser = number("stop"), allow_negative_numbers = true)]
    pub(crate) stop: Option<f64>,
    /// Directory to take FMUs from that a system names but does not hold (used only when given,
    /// and each use is reported)
    #[arg(long)]
    pub(crate) fmu_dir: Option<PathBuf>,
    /// Refuse an FMU whose model description breaks any rule of its standard (FMI 2.0 or 3.0)
    /// [default: refuse only
    /// what would make the run wrong or unsafe, and warn once per FMU and rule about the rest]
    #[arg(long)]
    pub(crate) strict: bool,
}

#[derive(Clone, Copy, clap::ValueEnum)]
pub(crate) enum BenchChoice {
    All,
    Models,
    Master,
    Containers,
    Logging,
    Campaigns,
}

#[derive(Clone, Copy, clap::ValueEnum)]
pub(crate) enum AlgorithmChoice {
    Jacobi,
    GaussSeidel,
}

impl MasterArgs {
    /// How the master couples the FMUs, as campaigns name it.
    pub(crate) fn coupling(&self) -> master::Coupling {
        master::Coupling {
            gauss_seidel: matches!(self.algorithm, AlgorithmChoice::GaussSeidel),
            input_derivatives: self.input_derivatives,
        }
    }
}

/// Parses a choice the studies library spells, listing its keys and their help as clap does for
/// its own enums.
pub(crate) fn choice<T: Choice + Send + Sync>() -> impl clap::builder::TypedValueParser<Value = T> {
    use clap::builder::{PossibleValue, PossibleValuesParser, TypedValueParser};
    PossibleValuesParser::new(T::ALL.iter().map(|c| PossibleValue::new(c.key()).help(c.help())))
        .try_map(|key| T::from_key(&key))
}

/// A `--set`: `component.variable=value`, its value read by its form.
pub(crate) fn setting(text: &str) -> Result<Setting, String> {
    text.parse::<Setting>().map_err(|e| format!("{e:#}"))
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::CommandFactory;
    use clap::builder::ValueParser;
    use studies::options::NUMBERS;

    /// What scripts give a number option, beside values in range.
    const TRIED: [&str; 14] =
        ["nan", "NaN", "inf", "-inf", "0", "-0", "-1", "1e308", "1e100", "1e-300", "1e-16", "0.5", "6", "1000"];

    /// Every (command, option) of the command line that takes a number, generated from clap's
    /// own definition of the commands: none may escape the shared table, and each must check
    /// exactly as the table (and with it Python) does.
    #[test]
    fn every_number_option_of_every_command_is_checked_by_the_shared_table() {
        let f64_type = ValueParser::new(|s: &str| s.parse::<f64>()).type_id();
        let cli = Cli::command();
        let mut found: Vec<(String, String)> = Vec::new();
        for command in cli.get_subcommands() {
            for arg in command.get_arguments() {
                if arg.get_value_parser().type_id() != f64_type {
                    continue;
                }
                let id = arg.get_id().as_str().to_string();
                let n = NUMBERS
                    .iter()
                    .find(|n| n.name == id && n.commands.contains(&command.get_name()))
                    .unwrap_or_else(|| panic!("{} --{id} takes a number the table does not list", command.get_name()));
                for text in TRIED {
                    let alone = clap::Command::new("t").arg(arg.clone().required(false));
                    let clap = alone.try_get_matches_from(["t", &format!("--{}", arg.get_long().unwrap()), text]);
                    let table = studies::options::parse(n.name, text);
                    assert_eq!(
                        clap.is_ok(),
                        table.is_ok(),
                        "{} --{id} {text}: clap {:?}, table {table:?}",
                        command.get_name(),
                        clap.as_ref().err().map(|e| e.to_string())
                    );
                }
                found.push((command.get_name().to_string(), id));
            }
        }
        for n in NUMBERS {
            for command in n.commands {
                assert!(
                    found.contains(&(command.to_string(), n.name.to_string())),
                    "the table lists {command} --{}, which the command line does not take as a number",
                    n.name
                );
            }
        }
    }
}
