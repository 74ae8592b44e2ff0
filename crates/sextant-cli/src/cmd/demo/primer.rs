//! The first part of `sextant demo`: the primer's worked examples (Appendix A.1–A.3), computed
//! by [`sextant_pipeline::demo::primer`] and printed beside the values the primer prints. It
//! fails if any computed value disagrees with the primer beyond the primer's printed precision.

use anyhow::bail;
use sextant_pipeline::demo::primer;

/// Computes and prints the Appendix A examples.
pub fn run() -> anyhow::Result<()> {
    let examples = primer::examples()?;
    let mut failures = 0;
    println!("Sextant demo: the Inertial Navigation Primer's worked examples (Appendix A)\n");
    for example in &examples {
        println!("{}", example.title);
        println!(
            "  {:<34} {:>14} {:>12} {:>10}",
            "quantity", "sextant", "primer", "agrees"
        );
        for check in &example.checks {
            let ok = check.passes();
            failures += usize::from(!ok);
            println!(
                "  {:<34} {:>14.6} {:>12} {:>10}",
                check.label,
                check.computed,
                format_primer(check.primer, check.tolerance),
                if ok { "yes" } else { "NO" }
            );
        }
        if let Some(note) = &example.note {
            println!("  note: {note}");
        }
        println!();
    }
    if failures > 0 {
        bail!("{failures} value(s) disagree with the primer");
    }
    println!("All values agree with the primer to its printed precision.");
    Ok(())
}

/// Prints the primer's value with as many decimals as it was printed with.
fn format_primer(value: f64, tolerance: f64) -> String {
    let decimals = (-(2.0 * tolerance).log10()).round().max(0.0) as usize;
    format!("{value:.decimals$}")
}
