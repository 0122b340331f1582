//! Where each unknown of the thermal network lives in the state vector.

/// Layout of the state vector `x`:
/// `[envelope (ne) | membrane (nm) | T_gas, T_ballonet, m_ballonet | glass (na) | cells (na) | substrate (na)]`.
/// The first `coupled()` entries form the radiatively coupled block the Newton solve treats
/// densely; the array layers (3 per array element) are condensed per element.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct StateLayout {
    /// Envelope elements, membrane elements, array elements.
    pub ne: usize,
    pub nm: usize,
    pub na: usize,
}

/// The three layers of an array element, in their order in the state vector.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ArrayLayer {
    Glass = 0,
    Cells = 1,
    Substrate = 2,
}

impl StateLayout {
    /// Length of the state vector.
    pub fn len(&self) -> usize {
        self.ne + self.nm + 3 + 3 * self.na
    }
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// Size of the dense (radiatively coupled) block: envelope, membrane and the three gas unknowns.
    pub fn coupled(&self) -> usize {
        self.ne + self.nm + 3
    }
    pub fn envelope(&self, i: usize) -> usize {
        i
    }
    pub fn membrane(&self, j: usize) -> usize {
        self.ne + j
    }
    /// Helium temperature.
    pub fn t_gas(&self) -> usize {
        self.ne + self.nm
    }
    /// Ballonet air temperature.
    pub fn t_ballonet(&self) -> usize {
        self.ne + self.nm + 1
    }
    /// Ballonet air mass (the one unknown that is not a temperature).
    pub fn m_ballonet(&self) -> usize {
        self.ne + self.nm + 2
    }
    /// Layer `l` of array element `a`.
    pub fn layer(&self, l: ArrayLayer, a: usize) -> usize {
        self.coupled() + l as usize * self.na + a
    }
    pub fn glass(&self, a: usize) -> usize {
        self.layer(ArrayLayer::Glass, a)
    }
    pub fn cells(&self, a: usize) -> usize {
        self.layer(ArrayLayer::Cells, a)
    }
    pub fn substrate(&self, a: usize) -> usize {
        self.layer(ArrayLayer::Substrate, a)
    }
    /// The three layers of array element `a`, glass first.
    pub fn array_chain(&self, a: usize) -> [usize; 3] {
        [self.glass(a), self.cells(a), self.substrate(a)]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_unknown_has_exactly_one_slot() {
        let l = StateLayout { ne: 7, nm: 3, na: 2 };
        let mut seen = vec![0; l.len()];
        for i in 0..l.ne {
            seen[l.envelope(i)] += 1;
        }
        for j in 0..l.nm {
            seen[l.membrane(j)] += 1;
        }
        for k in [l.t_gas(), l.t_ballonet(), l.m_ballonet()] {
            seen[k] += 1;
        }
        for a in 0..l.na {
            for k in l.array_chain(a) {
                assert!(k >= l.coupled());
                seen[k] += 1;
            }
        }
        assert!(seen.iter().all(|&c| c == 1), "{seen:?}");
        assert_eq!(l.m_ballonet() + 1, l.coupled());
    }
}
