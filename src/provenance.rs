//! Provenance of results: the tool version, the simulation-model revision and the content
//! digests (SHA-256) that identify inputs, conditions and cache entries.

use sha2::{Digest, Sha256};

/// Version of the tool that enters every content hash.
pub const TOOL_VERSION: &str = env!("CARGO_PKG_VERSION");

/// Revision of the simulation model, the second part of every condition id and cache entry.
/// **Bump it in any change that alters the result of `route::condition::simulate_condition` for
/// the same `Condition`** (physics, integrator, observers, defaults that are not part of the
/// condition): the version alone would let a development build reuse entries computed by older
/// physics under the same version number. What each revision changed is in `CHANGELOG.md`.
pub const MODEL_REVISION: u32 = 14;

/// Lower-case hex of bytes.
pub fn hex(bytes: &[u8]) -> String {
    const H: &[u8; 16] = b"0123456789abcdef";
    let mut s = String::with_capacity(2 * bytes.len());
    for b in bytes {
        s.push(H[(b >> 4) as usize] as char);
        s.push(H[(b & 15) as usize] as char);
    }
    s
}

/// SHA-256 of `bytes`, hex.
pub fn sha256_hex(bytes: &[u8]) -> String {
    hex(&Sha256::digest(bytes))
}
