//! Integration tests of `splice-lfd` (one binary, one module per topic).

mod product_errors;
mod product_props;
