//! `driveline study`: a parameter study's variants on every core (rayon), one CSV row each.

use anyhow::Context;
use driveline::io::study_file::write_results;
use driveline::study::Study;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use rayon::prelude::*;
use std::io::IsTerminal;
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// Study file (`driveline-study/1`).
    study: PathBuf,
    /// CSV file to write (default: standard output).
    #[arg(long)]
    output: Option<PathBuf>,
    /// Worker threads (default: every core).
    #[arg(long)]
    threads: Option<usize>,
}

pub fn run(args: Args) -> anyhow::Result<()> {
    let study = Study::from_path(&args.study)?;
    let variants = study.variants();
    let mut pool = rayon::ThreadPoolBuilder::new();
    if let Some(n) = args.threads {
        anyhow::ensure!(n >= 1, "--threads: at least one thread, got {n}");
        pool = pool.num_threads(n);
    }
    let pool = pool.build().context("starting the worker threads")?;
    // A bar on a terminal only (none when standard error is redirected).
    let bar = ProgressBar::with_draw_target(
        Some(variants.len() as u64),
        if std::io::stderr().is_terminal() {
            ProgressDrawTarget::stderr()
        } else {
            ProgressDrawTarget::hidden()
        },
    );
    bar.set_style(
        ProgressStyle::with_template("{bar:40} {pos}/{len} variants, {elapsed} (eta {eta})")
            .expect("a valid template"),
    );
    // Each variant on its own simulator; collected in the variants' order, whatever thread
    // ran which.
    let results: Vec<Result<Vec<f64>, String>> = pool.install(|| {
        variants
            .par_iter()
            .map(|v| {
                let result = study.run_variant(v);
                bar.inc(1);
                result
            })
            .collect()
    });
    bar.finish_and_clear();
    let failed = results.iter().filter(|r| r.is_err()).count();
    match &args.output {
        Some(path) => {
            let mut f = std::io::BufWriter::new(
                std::fs::File::create(path).with_context(|| format!("{}", path.display()))?,
            );
            write_results(&mut f, &study, &variants, &results)
                .with_context(|| format!("{}", path.display()))?;
            eprintln!(
                "{} variants ({failed} failed) written to {}",
                variants.len(),
                path.display()
            );
        }
        None => write_results(&mut std::io::stdout().lock(), &study, &variants, &results)?,
    }
    Ok(())
}
