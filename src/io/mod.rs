//! Bytes in and bytes out: containers and buffers, accessor decoding, track reading, the writer.

pub mod accessor;
pub mod anim_bytes;
pub mod animation;
pub mod bytes;
pub mod glb;
pub mod json;
pub(crate) mod read;
pub mod source;
pub mod uri;
pub mod write;
