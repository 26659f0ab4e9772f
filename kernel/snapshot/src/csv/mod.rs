//! The CSV form of a snapshot.
//!
//! ```text
//! # gdisph snapshot
//! # time = 0.2
//! # dimension = 1
//! # box_size = 2.0,2.0,2.0
//! # kernel_gamma = 2.0
//! # scheme = "gdisph"
//! # gamma = 1.4
//! # n = 100
//! x,vx,rho,u,p,h,m,id
//! 0.00125,0.0,1.0,2.5,1.0,0.0031,0.00125,1
//! ```
//!
//! - **Header row**: the first line that is neither blank nor a comment names the columns, from
//!   [`COLUMNS`] (`x,y,z,vx,vy,vz,rho,u,p,rho_scheme,h,m,id`), in any order. Only `x` is required; a
//!   repeated name is an error, an unknown name is ignored (its column is skipped).
//! - **Comments**: lines starting with `#`. Those before the header row may be `# key = value`:
//!   the reserved keys `time`, `dimension`, `box_size` (one or three comma-separated numbers) and
//!   `kernel_gamma` set the header values; any other key is a [`Metadata`](super::Metadata)
//!   entry: a value in double quotes is a string (with `\"`, `\\`, `\n`, `\r`, `\t` escapes), an
//!   integer literal an i64, another number an f64 (we always write f64s with a `.` or an
//!   exponent), anything else an unquoted string. Comments without `=` are free text.
//! - **Rows**: one particle per line, as many cells as header names; numbers as Rust parses them
//!   (`1.5`, `1e-7`); ids as unsigned integers. A NaN or an infinity is an error.
//! - **Missing columns**: `y`, `z` → 0; no velocity column at all → zero velocities and
//!   [`Field::Velocities`](super::Field) in [`Snapshot::absent`](super::Snapshot::absent); no
//!   `rho`, `u`, `h` or `m` → zeros and that field in `absent`; no `p` → `pressures = None`; no
//!   `id` → ids 1..=N and [`Field::Ids`](super::Field) in `absent`. Missing header values:
//!   `time` 0, `box_size` zeros (unknown), `kernel_gamma` none, `dimension` from the columns
//!   (3 with `z` or `vz`, 2 with `y` or `vy`, else 1).
//!
//! Writing puts the columns in [`COLUMNS`] order and leaves out those beyond the dimension (`y`,
//! `z`, `vy`, `vz` in 1D; `z`, `vz` in 2D), the fields in `absent` and `p` when there are no
//! pressures; floats are written in the shortest form that reads back to the same f64, so a CSV
//! round trip is exact. A metadata key that is reserved, empty, or holds `=`, `#` or a line
//! break cannot be written. Errors name the file, the line (1-based) and the column.

mod read;
mod write;

pub(crate) use read::parse;
pub(crate) use write::render;

/// The column names, in the order they are written.
pub const COLUMNS: [&str; 13] = ["x", "y", "z", "vx", "vy", "vz", "rho", "u", "p", "rho_scheme", "h", "m", "id"];

/// The comment keys that hold header values rather than metadata.
pub const RESERVED_KEYS: [&str; 4] = ["time", "dimension", "box_size", "kernel_gamma"];
