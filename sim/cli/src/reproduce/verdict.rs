//! The report's verdicts: each claim of the paper, what the model gives, and whether they agree.
//!
//! Every verdict is judged from numbers computed in the same run (a trend's direction, a
//! multiplier's modulus, a largest deviation against a tolerance stated in the verdict), never
//! written in by hand; `walker reproduce` writes them as a table at the top of the report and
//! prints them, as a plain table, at the end of its run.

use std::fmt::Write as _;

/// Whether the model agrees with a claim.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Agreement {
    /// The claim holds in the model.
    Yes,
    /// Part of the claim holds (the verdict's text says which).
    Partly,
    /// The claim does not hold.
    No,
}

impl Agreement {
    /// `yes`, `partly` or `no`.
    pub fn as_str(self) -> &'static str {
        match self {
            Agreement::Yes => "yes",
            Agreement::Partly => "partly",
            Agreement::No => "no",
        }
    }

    /// `Yes` when `holds`, else `No`.
    pub fn of(holds: bool) -> Self {
        if holds {
            Agreement::Yes
        } else {
            Agreement::No
        }
    }
}

/// One claim of the paper checked against the model.
#[derive(Clone, Debug, PartialEq)]
pub struct Verdict {
    /// The figure the claim belongs to, e.g. `fig10`.
    pub figure: String,
    /// The claim, in short.
    pub claim: String,
    /// What the model gives, with numbers.
    pub ours: String,
    /// Whether they agree.
    pub agrees: Agreement,
}

impl Verdict {
    /// A verdict for `figure`.
    pub fn new(figure: &str, claim: &str, ours: String, agrees: Agreement) -> Self {
        Verdict {
            figure: figure.into(),
            claim: claim.into(),
            ours,
            agrees,
        }
    }
}

/// The verdicts as a Markdown table (claim, figure, ours, agree?).
pub fn markdown_table(v: &[Verdict]) -> String {
    let mut s =
        String::from("| claim (paper, section IV) | figure | ours | agree? |\n|---|---|---|---|\n");
    for d in v {
        let cell = |t: &str| t.replace('|', "\\|");
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} |",
            cell(&d.claim),
            d.figure,
            cell(&d.ours),
            d.agrees.as_str()
        );
    }
    s
}

/// The verdicts as a plain-text table: figure, agree?, claim, ours; columns padded to align.
pub fn plain_table(v: &[Verdict]) -> String {
    let w_fig = v
        .iter()
        .map(|d| d.figure.chars().count())
        .max()
        .unwrap_or(0)
        .max(6);
    let w_claim = v
        .iter()
        .map(|d| d.claim.chars().count())
        .max()
        .unwrap_or(0)
        .max(5);
    let mut s = format!(
        "{:<w_fig$}  {:<6}  {:<w_claim$}  ours\n",
        "figure", "agree?", "claim"
    );
    for d in v {
        let _ = writeln!(
            s,
            "{:<w_fig$}  {:<6}  {:<w_claim$}  {}",
            d.figure,
            d.agrees.as_str(),
            d.claim,
            d.ours
        );
    }
    s
}

/// The direction of a trend text from [`super::trend`]: the words before its parenthesis.
pub(crate) fn direction(trend: &str) -> &str {
    trend.split(" (").next().unwrap_or(trend).trim()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tables_list_every_verdict_aligned() {
        let v = vec![
            Verdict::new(
                "fig7",
                "a stable cycle",
                "unstable, |mu| 1.68".into(),
                Agreement::No,
            ),
            Verdict::new(
                "fig11",
                "period falls with slope",
                "a | b".into(),
                Agreement::Yes,
            ),
        ];
        let plain = plain_table(&v);
        let lines: Vec<&str> = plain.lines().collect();
        assert_eq!(lines.len(), 3);
        assert!(lines[1].starts_with("fig7    no      a stable cycle           unstable"));
        assert!(lines[2].starts_with("fig11   yes     period falls with slope  a | b"));
        let md = markdown_table(&v);
        assert!(md.contains("| period falls with slope | fig11 | a \\| b | yes |"));
        assert_eq!(
            direction("monotonically increasing (1 at 2 -> 3 at 4)"),
            "monotonically increasing"
        );
    }
}
