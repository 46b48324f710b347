//! The rendering layer shared by every output: one document model (headings, paragraphs, lists
//! and tables of styled text) rendered to Markdown, HTML and plain text, one number formatter
//! and one escape per format. It depends on nothing else in the crate, so every stage can use
//! it; the stages build documents from their own data.

pub mod doc;
pub mod escape;
pub mod junit;
pub mod number;

pub use doc::{with_inline_code, Align, Block, Doc, Span, Table};
pub use escape::{esc_html, esc_md_cell, esc_xml};
pub use number::{num, num_exact};
