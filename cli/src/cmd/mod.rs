//! One module per subcommand.

pub mod bench;
pub mod bench_run;
pub mod converge;
pub mod fuzz;
pub mod fuzz_state;
pub mod kernel;
pub mod plot;
pub mod precision;
pub mod precision_state;
pub mod reference;
pub mod riemann;
pub mod run;
pub mod runs;
pub mod study;
pub mod validate;
