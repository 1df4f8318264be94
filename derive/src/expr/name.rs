//! Interned symbol names: [`Name`].
//!
//! Why: variables are compared at every step of every polynomial operation (monomials are sorted
//! lists of variables), and a profile of the N-link chain put a third of the derivation in string
//! comparison, reference counting and freeing of `Arc<str>` names. A `Name` is a copyable pointer
//! to the one interned copy of its text, so equality is a pointer comparison; its order is the
//! order of the texts (the order variables are listed and printed in), decided
//! by the first eight bytes packed into an integer, and by the texts only past them. Each name
//! also carries a weight hashed from its text (see [`TERM_ORDER_SALT`]), its share of a monomial's place in the monomial
//! order (poly.rs), which leaves the text order to ties and to the printers.
//! Interned texts live for the whole process: their number is bounded by the distinct names
//! of the models a process derives.

use std::cmp::Ordering;
use std::collections::HashSet;
use std::hash::{Hash, Hasher};
use std::sync::{Mutex, OnceLock};

/// An interned symbol name (see the module doc).
#[derive(Clone, Copy)]
pub struct Name {
    /// The first eight bytes, big-endian, zero-padded: the text order for different prefixes.
    key: u64,
    /// The weight of the name's variables in the monomial order (see [`Name::weight`]).
    weight: u32,
    text: &'static str,
}

impl Name {
    /// The interned name of `text` (one copy of each text for the whole run).
    pub fn new(text: &str) -> Name {
        static TABLE: OnceLock<Mutex<HashSet<&'static str>>> = OnceLock::new();
        let table = TABLE.get_or_init(|| Mutex::new(HashSet::new()));
        let mut t = match table.lock() {
            Ok(t) => t,
            // The set is only ever inserted into: a panic elsewhere leaves it intact.
            Err(poisoned) => poisoned.into_inner(),
        };
        let text: &'static str = match t.get(text) {
            Some(s) => s,
            None => {
                let s: &'static str = Box::leak(text.to_owned().into_boxed_str());
                t.insert(s);
                s
            }
        };
        let mut bytes = [0u8; 8];
        for (b, c) in bytes.iter_mut().zip(text.bytes()) {
            *b = c;
        }
        Name {
            key: u64::from_be_bytes(bytes),
            weight: fnv1a(text.as_bytes()),
            text,
        }
    }
    /// A fixed pseudo-random weight in `1..2^20` from the text alone (FNV-1a; salted by
    /// [`TERM_ORDER_SALT`] when that is set), the name's share
    /// of a monomial's weight in the monomial order (`poly::Monomial`): two names almost never
    /// share it, and it does not depend on where the name sorts among the others.
    pub fn weight(&self) -> u32 {
        self.weight
    }
    /// The name's text.
    pub fn as_str(&self) -> &'static str {
        self.text
    }
}

/// The environment variable that salts every name's weight, so that a process derives in
/// another term order: for the test that what is printed does not depend on the order
/// (tests/tests/term_order.rs), which also checks that the salt took effect. Read at the
/// first [`Name::new`] of a process; unset or not an unsigned integer, no salt. A salt changes
/// how much work a derivation takes and, near its budget, which steps are solved symbolically
/// (build scripts rerun when it changes).
#[doc(hidden)]
pub const TERM_ORDER_SALT: &str = "WALKER_TERM_ORDER_SALT";

fn salt() -> u64 {
    static SALT: OnceLock<u64> = OnceLock::new();
    *SALT.get_or_init(|| {
        std::env::var(TERM_ORDER_SALT)
            .ok()
            .and_then(|s| s.parse().ok())
            .unwrap_or(0)
    })
}

/// FNV-1a of `bytes` (its start salted, see [`TERM_ORDER_SALT`]), folded to 20 bits and made
/// nonzero.
fn fnv1a(bytes: &[u8]) -> u32 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325 ^ salt();
    for b in bytes {
        h ^= u64::from(*b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    (((h >> 40) ^ h) as u32 & 0x000f_ffff) | 1
}

impl PartialEq for Name {
    fn eq(&self, o: &Name) -> bool {
        // One interned copy per text: same text iff same pointer.
        std::ptr::eq(self.text, o.text)
    }
}
impl Eq for Name {}

impl Ord for Name {
    fn cmp(&self, o: &Name) -> Ordering {
        if std::ptr::eq(self.text, o.text) {
            return Ordering::Equal;
        }
        self.key.cmp(&o.key).then_with(|| self.text.cmp(o.text))
    }
}
impl PartialOrd for Name {
    fn partial_cmp(&self, o: &Name) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}

impl Hash for Name {
    fn hash<H: Hasher>(&self, h: &mut H) {
        self.text.hash(h)
    }
}

impl std::ops::Deref for Name {
    type Target = str;
    fn deref(&self) -> &str {
        self.text
    }
}

impl std::fmt::Display for Name {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.text)
    }
}

impl std::fmt::Debug for Name {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{:?}", self.text)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        /// Order and equality of names are those of their texts.
        #[test]
        fn names_order_as_their_texts(a in "[a-z_0-9]{0,12}", b in "[a-z_0-9]{0,12}") {
            let (x, y) = (Name::new(&a), Name::new(&b));
            prop_assert_eq!(x.cmp(&y), a.cmp(&b));
            prop_assert_eq!(x == y, a == b);
        }
    }
}
