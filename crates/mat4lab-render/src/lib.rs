//! Mat4 Lab render.
