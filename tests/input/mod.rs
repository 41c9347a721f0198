//! Reading what every stage reads (`aerie::input`): files (devices, folders and missing paths
//! refused), JSON documents of any depth Aerie writes, and the values of the size and time
//! options. Through the binary's readers: `tests/cli/inputs.rs`.

mod files;
mod json;
mod values;
