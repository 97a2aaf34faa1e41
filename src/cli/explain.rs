//! `skelc explain CODE`: the long form of a diagnostic, from the registry.

use clap::Args;

use super::Outcome;
use crate::diagnostics::codes;

#[derive(Debug, Args)]
pub struct ExplainArgs {
    /// A code (`E0206`) or a name (`unknown_name`, `unused_marker`); without
    /// one, every code is listed.
    pub code: Option<String>,
}

pub fn run(args: ExplainArgs) -> miette::Result<Outcome> {
    let Some(query) = args.code else {
        let mut out = String::new();
        for code in codes::ALL {
            out.push_str(&format!(
                "{}  {:<24} {}\n",
                code.id, code.name, code.summary
            ));
        }
        print!("{out}");
        return Ok(Outcome::Success);
    };
    match codes::lookup(&query) {
        Some(code) => {
            let kind = match code.lint {
                Some(_) => format!("warning, lint `{}` (can be allowed)", code.name),
                None => format!("error `{}`", code.name),
            };
            print!(
                "{}: {}\n{}\n\n{}\n",
                code.id, code.summary, kind, code.explanation
            );
            Ok(Outcome::Success)
        }
        None => Err(miette::miette!(
            help = "run `skelc explain` without a code to list every code",
            "`{query}` is not a skelc diagnostic code or name"
        )),
    }
}
