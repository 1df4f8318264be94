//! Starts from CSV text: a header naming state components, then one post-impact state a row.
//!
//! The file is a researcher's, often written by a script, so it is checked whole before anything
//! runs and every complaint names the line (1-based, counting every line of the file) and, where
//! there is one, the column. Columns map to state components by name, in any order; blank lines
//! and lines starting with `#` are skipped; a UTF-8 byte-order mark and Windows line ends are
//! accepted. Fields are separated by commas and are not quoted.

use crate::model::{State, Walker};

/// One start read from the file.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Start {
    /// Line of the file the start is on (1-based).
    pub line: usize,
    /// The post-impact state, in the model's state order.
    pub state: State,
}

/// Why CSV text is not a list of starts.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum StartsError {
    /// No header line (the text is empty, blank or only comments).
    #[error("no header line: the first line that is not blank or a # comment must name the state components, e.g. {names}")]
    Empty {
        /// The model's state components, listed as the header should name them.
        names: String,
    },
    /// A header names the same column twice.
    #[error("line {line}: column `{name}` appears twice in the header")]
    DuplicateColumn {
        /// Line of the file (1-based).
        line: usize,
        /// The column name as written in the header.
        name: String,
    },
    /// A header field is empty (e.g. a trailing comma).
    #[error("line {line}: header field {field} is empty; the header must name state components, e.g. {names}")]
    EmptyColumn {
        /// Line of the file (1-based).
        line: usize,
        /// Position of the field in the header (1-based).
        field: usize,
        /// The model's state components, listed as the header should name them.
        names: String,
    },
    /// A header names something that is not a state component of the model.
    #[error(
        "line {line}: `{name}` is not a state component of {model}; its state is {names}{hint}"
    )]
    UnknownColumn {
        /// Line of the file (1-based).
        line: usize,
        /// The column name as written in the header.
        name: String,
        /// Name of the model.
        model: String,
        /// The model's state components, listed as the header should name them.
        names: String,
        /// A note when the header looks separated by something other than commas.
        hint: String,
    },
    /// A state component has no column.
    #[error("line {line}: the header has no column for {missing}; the state of {model} is {names}, every component needs a column")]
    MissingColumn {
        /// Line of the file (1-based).
        line: usize,
        /// The state components that have no column, listed.
        missing: String,
        /// Name of the model.
        model: String,
        /// The model's state components, listed as the header should name them.
        names: String,
    },
    /// A row has more or fewer fields than the header.
    #[error("line {line}: {found} field(s), but the header (line {header}) has {expected}")]
    FieldCount {
        /// Line of the file (1-based).
        line: usize,
        /// Fields on the row.
        found: usize,
        /// Line of the header (1-based).
        header: usize,
        /// Fields in the header.
        expected: usize,
    },
    /// A field is empty.
    #[error("line {line}, column `{column}`: the field is empty; every start needs a number in every column")]
    EmptyField {
        /// Line of the file (1-based).
        line: usize,
        /// The state component of the field's column.
        column: String,
    },
    /// A field is not a number.
    #[error("line {line}, column `{column}`: `{text}` is not a number")]
    NotANumber {
        /// Line of the file (1-based).
        line: usize,
        /// The state component of the field's column.
        column: String,
        /// The field as written.
        text: String,
    },
    /// A field is a number but not a finite one (inf, NaN, or out of f64's range).
    #[error("line {line}, column `{column}`: `{text}` is not a finite number")]
    NotFinite {
        /// Line of the file (1-based).
        line: usize,
        /// The state component of the field's column.
        column: String,
        /// The field as written.
        text: String,
    },
    /// A field that is not 0 as written but reads as 0 (`1e-400`: below the smallest f64).
    #[error(
        "line {line}, column `{column}`: `{text}` {}",
        crate::number::UNDERFLOW
    )]
    Underflow {
        /// Line of the file (1-based).
        line: usize,
        /// The state component of the field's column.
        column: String,
        /// The field as written.
        text: String,
    },
    /// A header but no row.
    #[error(
        "the header (line {header}) is followed by no start: give one post-impact state a row"
    )]
    NoRows {
        /// Line of the header (1-based).
        header: usize,
    },
    /// The model has more coordinates than the simulator's fixed state holds.
    #[error("model {model} has more state components than the simulator supports")]
    TooLarge {
        /// Name of the model.
        model: String,
    },
}

/// A field as a message shows it: control characters (a NUL byte, an escape sequence that
/// would redraw the terminal) written as escapes, `\u{0}`, not echoed raw.
fn shown(field: &str) -> String {
    field
        .chars()
        .map(|c| {
            if c.is_control() {
                c.escape_default().to_string()
            } else {
                c.to_string()
            }
        })
        .collect()
}

/// The lines that carry data: (1-based line number, text without its line end).
fn data_lines(text: &str) -> impl Iterator<Item = (usize, &str)> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    text.lines().enumerate().filter_map(|(i, l)| {
        let t = l.trim();
        (!t.is_empty() && !t.starts_with('#')).then_some((i + 1, l))
    })
}

/// Parses CSV `text` into starts of `w`, every row checked before any is returned.
pub fn parse(w: &dyn Walker, text: &str) -> Result<Vec<Start>, StartsError> {
    let names = w.state_names();
    let listed = names.join(", ");
    let model = w.name().to_string();
    let mut lines = data_lines(text);
    let (header_line, header) = lines.next().ok_or_else(|| StartsError::Empty {
        names: listed.replace(", ", ","),
    })?;
    // Column j of the file holds state component columns[j].
    let mut columns: Vec<usize> = Vec::new();
    for (field, name) in header.split(',').map(str::trim).enumerate() {
        if name.is_empty() {
            return Err(StartsError::EmptyColumn {
                line: header_line,
                field: field + 1,
                names: listed.replace(", ", ","),
            });
        }
        let Some(i) = names.iter().position(|n| *n == name) else {
            let hint = if name.contains(';') || name.contains('\t') || name.contains(' ') {
                " (fields are separated by commas)".to_string()
            } else {
                String::new()
            };
            return Err(StartsError::UnknownColumn {
                line: header_line,
                name: shown(name),
                model,
                names: listed,
                hint,
            });
        };
        if columns.contains(&i) {
            return Err(StartsError::DuplicateColumn {
                line: header_line,
                name: shown(name),
            });
        }
        columns.push(i);
    }
    let missing: Vec<&str> = (0..names.len())
        .filter(|i| !columns.contains(i))
        .map(|i| names[i])
        .collect();
    if !missing.is_empty() {
        return Err(StartsError::MissingColumn {
            line: header_line,
            missing: missing.join(", "),
            model,
            names: listed,
        });
    }
    let zero = State::zeros(w.dof()).ok_or(StartsError::TooLarge { model })?;
    let mut starts = Vec::new();
    for (line, row) in lines {
        let fields: Vec<&str> = row.split(',').map(str::trim).collect();
        if fields.len() != columns.len() {
            return Err(StartsError::FieldCount {
                line,
                found: fields.len(),
                header: header_line,
                expected: columns.len(),
            });
        }
        let mut x = zero;
        for (&text, &i) in fields.iter().zip(&columns) {
            if text.is_empty() {
                return Err(StartsError::EmptyField {
                    line,
                    column: names[i].to_string(),
                });
            }
            let v: f64 = text.parse().map_err(|_| StartsError::NotANumber {
                line,
                column: names[i].to_string(),
                text: shown(text),
            })?;
            if !v.is_finite() {
                return Err(StartsError::NotFinite {
                    line,
                    column: names[i].to_string(),
                    text: shown(text),
                });
            }
            if crate::number::reads_as_zero(text, v) {
                return Err(StartsError::Underflow {
                    line,
                    column: names[i].to_string(),
                    text: shown(text),
                });
            }
            x[i] = v;
        }
        starts.push(Start { line, state: x });
    }
    if starts.is_empty() {
        return Err(StartsError::NoRows {
            header: header_line,
        });
    }
    Ok(starts)
}
