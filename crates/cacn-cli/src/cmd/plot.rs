//! `cacn plot DIR`: the plots and replay page of a run folder, drawn again from its files.

use std::path::PathBuf;

use crate::error::{CliError, io_error};

/// Arguments of `cacn plot`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The folder of a run (`cacn run` or `cacn demo` wrote it).
    pub dir: PathBuf,
    /// Do not write replay.html.
    #[arg(long)]
    pub no_html: bool,
    /// Print nothing on success.
    #[arg(long, short)]
    pub quiet: bool,
}

/// Reads the folder and writes the SVG plots and `replay.html` into it.
pub fn run(args: Args) -> Result<(), CliError> {
    let run = cacn::run_folder::read_run_folder(&args.dir)?;
    let mut written = cacn::plot::write_run_plots(&run, &args.dir)
        .map_err(|e| CliError::other(format!("plotting: {e}")))?;
    if !args.no_html {
        let path = args.dir.join("replay.html");
        cacn::replay::write_replay(&run, &path).map_err(|e| io_error(&path, e))?;
        written.push(path);
    }
    if args.quiet {
        return Ok(());
    }
    let mut text = format!("wrote {}\n", args.dir.display());
    for p in &written {
        text.push_str(&format!("  {}\n", p.display()));
    }
    crate::stdout::print_bytes(text.as_bytes())
}
