//! The crate's error model (`aerie::Error`): every stage's error converts into it with `?`, keeps
//! its code, place and help, and renders against its file.

mod conversions;
