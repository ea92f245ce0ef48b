//! Mat4 Lab web.
