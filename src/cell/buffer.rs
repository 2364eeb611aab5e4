//! The buffer store: a small shelf next to the cell that keeps parts for later use.

use super::conveyor::Part;

/// The buffer store with a fixed capacity.
#[derive(Clone, Debug)]
pub struct Buffer {
    parts: Vec<Part>,
    capacity: usize,
}

impl Buffer {
    /// An empty buffer that holds up to `capacity` parts.
    pub fn new(capacity: usize) -> Buffer {
        Buffer {
            parts: Vec::new(),
            capacity,
        }
    }

    /// Store a part; gives it back when the buffer is full.
    pub fn store(&mut self, part: Part) -> Result<(), Part> {
        if self.parts.len() >= self.capacity {
            return Err(part);
        }
        self.parts.push(part);
        Ok(())
    }

    /// Take a stored part out.
    pub fn take(&mut self, id: u32) -> Option<Part> {
        let pos = self.parts.iter().position(|p| p.id == id)?;
        Some(self.parts.remove(pos))
    }

    /// The stored parts, oldest first.
    pub fn parts(&self) -> &[Part] {
        &self.parts
    }

    /// Whether another part fits.
    pub fn has_room(&self) -> bool {
        self.parts.len() < self.capacity
    }
}
