//! `cacn advise TRACE.daa [--method M]`: a recorded DAIDALUS trace replayed through a resolver
//! (open loop: the aircraft fly as recorded); per time, each advisory (aircraft, sense, target
//! altitude, rate) as CSV. The resolution half of the step, run without the simulator.

use std::io::{self, BufWriter};
use std::path::PathBuf;

use cacn::advise::{AdvisoryCsvWriter, each_advisory};
use cacn::formats::daa::load_daa;
use cacn::params::Params;
use cacn::resolve::resolver_by_name;

use crate::cmd::common::{MethodArg, method_values};
use crate::error::{CliError, io_error};

/// Arguments of `cacn advise`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// A DAIDALUS trace (.daa): every aircraft at every recorded time.
    pub trace: PathBuf,
    /// Resolution method.
    #[arg(long, default_value = "contraction", value_parser = method_values())]
    pub method: MethodArg,
    /// Seed of the methods that draw random numbers.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Output CSV file; `-` is standard output (the default).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// Reads the trace, replays it and writes the advisories, one at a time.
pub fn run(args: Args) -> Result<(), CliError> {
    let file = args.trace.display().to_string();
    let trace = load_daa(&args.trace).map_err(|e| CliError::input(format!("{file}: {e}")))?;
    let mut resolver = resolver_by_name(&args.method.0, args.seed)
        .map_err(|e| CliError::input(format!("--method: {e}")))?;
    let params = Params::default();
    match &args.out {
        Some(path) if path.as_os_str() != "-" => {
            let mut count = 0usize;
            // Written whole or not at all.
            cacn::atomic::write_file(path, |w| {
                let mut out = AdvisoryCsvWriter::new(w)?;
                each_advisory(&trace, resolver.as_mut(), &params, &mut |a| {
                    count += 1;
                    out.write(&a)
                })?;
                out.finish()
            })
            .map_err(|e| io_error(path, e))?;
            crate::stdout::print(&format!("wrote {count} advisories to {}\n", path.display()))
        }
        _ => crate::stdout::finish((|| {
            let stdout = io::stdout();
            let mut lock = BufWriter::new(stdout.lock());
            let mut out = AdvisoryCsvWriter::new(&mut lock)?;
            each_advisory(&trace, resolver.as_mut(), &params, &mut |a| out.write(&a))?;
            out.finish()
        })()),
    }
}
