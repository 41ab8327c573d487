//! `samara`: the command line over the samara library.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Result;
use clap::{Parser, Subcommand};
use samara::scenario::PRESETS;

mod figures;
mod flight;
mod output;
mod report;
mod reproduce;
mod scenario_file;
mod study;
mod summaries;
mod thesis_figures;

use scenario_file::InputError;

/// Flight simulation of samara-inspired vehicles steered by a moving mass.
#[derive(Parser)]
#[command(name = "samara", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(clap::Args)]
struct ScenarioArgs {
    /// A scenario file (TOML).
    file: Option<PathBuf>,
    /// A built-in preset instead of a file (see `samara presets`).
    #[arg(long)]
    preset: Option<String>,
    /// Override a key, e.g. --set actuator.t1_s=4.0 (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    sets: Vec<String>,
}

#[derive(Subcommand)]
enum Command {
    /// Run one flight and write trajectory.csv/.parquet, scenario.toml and summary.json.
    Run {
        #[command(flatten)]
        scenario: ScenarioArgs,
        /// Output folder.
        #[arg(long, default_value = "out")]
        out: PathBuf,
    },
    /// List the built-in presets.
    Presets,
    /// Run a study (a base scenario and a sweep) in parallel; resumable and shardable.
    Sweep {
        /// The study file (TOML): name, preset or scenario, set, mode, [[sweep]] key/values.
        file: PathBuf,
        /// Output folder.
        #[arg(long)]
        out: PathBuf,
        /// Continue an interrupted study in OUT, keeping every finished run (a changed
        /// study grows: runs that fly the same flight are kept).
        #[arg(long)]
        resume: bool,
        /// With --resume: run again the runs that failed or were invalid.
        #[arg(long)]
        retry_failed: bool,
        /// Run only part of the study: i/N takes runs whose index modulo N is i.
        #[arg(long)]
        shard: Option<samara::study::Shard>,
        /// Hide the progress bar.
        #[arg(long)]
        quiet: bool,
        /// Write no per-run folders: one summary table (summaries.parquet), streamed in part
        /// files as runs finish; for large and Monte Carlo studies.
        #[arg(long)]
        summaries_only: bool,
    },
    /// Run one case of a study again with full output (trajectory and all run files).
    Rerun {
        /// The study's output folder (it holds study.json).
        study_dir: PathBuf,
        /// The case number (from 0), as the summaries table's `case` column gives it.
        case: usize,
        /// Output folder; default STUDY_DIR/rerun/case-NNNNNN.
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Regenerate every study, figure and table of the thesis's chapters 4 and 5.
    Reproduce {
        /// Output folder for figures, data and report.md/report.html.
        #[arg(long, default_value = "results")]
        out: PathBuf,
    },
    /// Print the fully resolved scenario as TOML.
    ShowScenario {
        #[command(flatten)]
        scenario: ScenarioArgs,
    },
}

fn run(cli: Cli) -> Result<ExitCode> {
    match cli.command {
        Command::Presets => {
            for (name, what) in PRESETS {
                println!("{name:<10} {what}");
            }
            Ok(ExitCode::SUCCESS)
        }
        Command::Sweep {
            file,
            out,
            resume,
            retry_failed,
            shard,
            quiet,
            summaries_only,
        } => {
            let (st, definition) = study::load(&file)?;
            let opts = study::Options {
                resume,
                retry_failed,
                shard,
                progress: !quiet,
                summaries_only,
                definition: Some(definition),
            };
            let o = study::run_study(&st, &out, &opts)?;
            eprintln!(
                "{}: {} runs computed, {} already finished ({} kept from an earlier definition), {} failed ({} invalid; see summaries.csv); wrote {}",
                st.name,
                o.computed,
                o.skipped,
                o.reused,
                o.failed,
                o.invalid,
                out.display()
            );
            // 0: every run flew to its end; 1: some run failed; 2: every run was invalid
            Ok(ExitCode::from(o.exit_code()))
        }
        Command::Rerun {
            study_dir,
            case,
            out,
        } => {
            let (spec, scenario) = study::case_of(&study_dir, case)?;
            let out =
                out.unwrap_or_else(|| study_dir.join("rerun").join(format!("case-{case:06}")));
            let flown = flight::fly(&out, &scenario, &[], &[], &[])?
                .map_err(|e| InputError(e.to_string()))?;
            eprintln!(
                "{} ({}): {}; wrote {}",
                spec.id,
                spec.label,
                flown.termination,
                out.display()
            );
            Ok(ExitCode::SUCCESS)
        }
        Command::Reproduce { out } => {
            reproduce::reproduce(&out)?;
            Ok(ExitCode::SUCCESS)
        }
        Command::ShowScenario { scenario } => {
            let s = scenario_file::load(
                scenario.preset.as_deref(),
                scenario.file.as_deref(),
                &scenario.sets,
            )?;
            print!("{}", toml::to_string(&s)?);
            Ok(ExitCode::SUCCESS)
        }
        Command::Run { scenario, out } => {
            let mut inputs = Vec::new();
            let s = scenario_file::load_recording(
                scenario.preset.as_deref(),
                scenario.file.as_deref(),
                &scenario.sets,
                &mut inputs,
            )?;
            // samples stream to the files as they are computed: memory stays flat
            let flown =
                flight::fly(&out, &s, &inputs, &[], &[])?.map_err(|e| InputError(e.to_string()))?;
            let num = |k: &str| flown.summary[k].as_f64().unwrap_or(f64::NAN);
            eprintln!(
                "{}: {} samples to t = {:.4} s, {} RHS evaluations, {:.1} ms; wrote {}",
                s.name,
                flown.samples,
                num("t_final_s"),
                num("rhs_evaluations"),
                1e3 * num("wall_time_s"),
                out.display()
            );
            if let Some(failure) = flown.termination.failure() {
                eprintln!("error: {failure} (what was computed up to then is written)");
                return Ok(ExitCode::from(1));
            }
            Ok(ExitCode::SUCCESS)
        }
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match run(cli) {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e:#}");
            if e.downcast_ref::<InputError>().is_some() {
                ExitCode::from(2)
            } else {
                ExitCode::from(1)
            }
        }
    }
}
