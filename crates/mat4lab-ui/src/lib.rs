//! Mat4 Lab UI.
