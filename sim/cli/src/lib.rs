//! walker-cli: the `walker` command ([`cli`]: argument parsing, every subcommand, the indicatif
//! progress adapter) and the reproduction of the crossed-frames paper ([`reproduce`]: its
//! figures and the report that checks its claims), over the models it is given.
//!
//! It is a crate of its own, beside walker-sim rather than in it or in walker-generated, for two
//! reasons. The simulation library stays free of user interface and of one paper's code: it
//! reports progress through `walker_sim::progress::Progress` and knows no command line. And a
//! model edit does not recompile it: like walker-sim it depends on no generated model (the
//! `walker` binary in walker-generated passes its registry, [`cli::Models`]), so an edit
//! recompiles walker-generated and relinks the binary, nothing here (docs/performance.md).

#![warn(missing_docs)]

pub mod cli;
pub mod reproduce;
