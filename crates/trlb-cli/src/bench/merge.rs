//! `trlb bench --merge OUT PART...`: the files of several shards (or of the Python runner)
//! into one, by the rules resume follows: every key once (the first line read wins, OUT's own
//! lines first with --resume), torn last lines dropped, a file holding a line that is not a
//! record refused.

use std::collections::HashMap;
use std::path::PathBuf;

use super::record::{Record, read_records, rewrite};
use super::{BenchArgs, finish, prepare_output};
use crate::{Failure, bad_input};

/// Merges the PART files (the positional arguments) into OUT, atomically, then prints the
/// summary (and plots, OMPL logs) of the whole.
pub fn run(args: &BenchArgs) -> Result<(), Failure> {
    let out = args.out();
    if args.sets.is_empty() {
        return Err(bad_input(
            "--merge needs the files to merge: trlb bench --merge OUT PART...",
        ));
    }
    args.refuse_same_outputs()?;
    let parts: Vec<PathBuf> = args.sets.iter().map(PathBuf::from).collect();
    crate::out::refuse_inputs(out, &parts)?;
    for plot in args.plot.iter().chain(&args.anytime_plot) {
        crate::out::refuse_inputs(plot, &parts)?;
    }
    // Read every part before OUT is touched: a foreign part leaves OUT as it was.
    let mut read = Vec::with_capacity(parts.len());
    for part in &parts {
        match std::fs::metadata(part) {
            Ok(m) if m.is_file() => {}
            Ok(_) => {
                return Err(bad_input(format!(
                    "{}: not a regular file: --merge reads the JSON-lines files of sweeps",
                    part.display()
                )));
            }
            Err(e) => {
                return Err(bad_input(format!(
                    "{}: cannot read the file to merge: {e}",
                    part.display()
                )));
            }
        }
        let c = read_records(part)?;
        if let Some(&line) = c.bad_lines.first() {
            return Err(bad_input(format!(
                "{}: line {line} is not a trlb bench record ({} such lines): not a sweep's output?",
                part.display(),
                c.bad_lines.len()
            )));
        }
        if c.torn_tail {
            crate::note!("trlb: {}: dropping an incomplete last line", part.display());
        }
        read.push((part, c));
    }
    let mut all = prepare_output(args)?;
    let mut index: HashMap<(String, String, u64), usize> =
        all.iter().enumerate().map(|(i, r)| (r.key(), i)).collect();
    let (mut repeated, mut differing) = (0usize, 0usize);
    for (_, c) in read {
        repeated += c.duplicates;
        for r in c.records {
            match index.get(&r.key()) {
                Some(&i) => {
                    repeated += 1;
                    if !same_run(&all[i], &r) {
                        differing += 1;
                    }
                }
                None => {
                    index.insert(r.key(), all.len());
                    all.push(r);
                }
            }
        }
    }
    if repeated > 0 {
        crate::note!("trlb: dropping {repeated} repeated run(s) (the first line of each is kept)");
    }
    if differing > 0 {
        crate::note!(
            "trlb: {differing} of the repeated runs differ in status or actions from the line kept (different time limits or builds?)"
        );
    }
    rewrite(out, &all)?;
    crate::note!(
        "trlb: {} runs from {} file(s) in {}",
        all.len(),
        parts.len(),
        out.display()
    );
    finish(args, &all, 0, None)
}

/// The same outcome: status and action count (times differ from run to run).
fn same_run(a: &Record, b: &Record) -> bool {
    a.status == b.status && a.stats.plan.actions == b.stats.plan.actions
}
