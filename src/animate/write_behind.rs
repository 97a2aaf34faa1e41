//! Solved frames on their way to the writer, in batches: `build
//! --animate` turns a batch into Euler angles and the output's text while
//! the frames after it are read and solved (`animate::stages` shares the
//! stages between the cores).

use glam::{DMat3, DQuat, DVec3};

use super::motion::Solved;

/// Solved frames, frame-major; filled again and again, so memory stays
/// flat however long the take.
#[derive(Debug, Default)]
pub struct SolvedBatch {
    numbers: Vec<i64>,
    times: Vec<f64>,
    world: Vec<DQuat>,
    matrices: Vec<DMat3>,
    positions: Vec<DVec3>,
}

impl SolvedBatch {
    pub fn len(&self) -> usize {
        self.numbers.len()
    }

    pub fn is_empty(&self) -> bool {
        self.numbers.is_empty()
    }

    pub fn clear(&mut self) {
        self.numbers.clear();
        self.times.clear();
        self.world.clear();
        self.matrices.clear();
        self.positions.clear();
    }

    /// Keeps a copy of `frame` (every frame of a batch has as many joints).
    pub fn push(&mut self, frame: &Solved<'_>) {
        self.numbers.push(frame.number);
        self.times.push(frame.time);
        self.world.extend_from_slice(frame.world);
        self.matrices.extend_from_slice(frame.matrices);
        self.positions.extend_from_slice(frame.positions);
    }

    /// The frames, in the order they were pushed.
    pub fn frames(&self) -> impl Iterator<Item = Solved<'_>> {
        let joints = self.world.len().checked_div(self.len()).unwrap_or(0);
        (0..self.len()).map(move |index| {
            let of = index * joints..(index + 1) * joints;
            Solved {
                number: self.numbers[index],
                time: self.times[index],
                world: &self.world[of.clone()],
                matrices: &self.matrices[of.clone()],
                positions: &self.positions[of],
            }
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_batch_gives_back_the_frames_pushed_into_it() {
        let mut batch = SolvedBatch::default();
        for round in 0..2 {
            batch.clear();
            assert!(batch.is_empty());
            for number in 1..=5 {
                let x = f64::from(number * 10 + round);
                let world = [DQuat::from_rotation_z(x), DQuat::IDENTITY];
                let matrices = [DMat3::from_quat(world[0]), DMat3::IDENTITY];
                let positions = [DVec3::new(x, 0.0, 0.0), DVec3::new(0.0, x, 0.0)];
                batch.push(&Solved {
                    number: i64::from(number),
                    time: x / 100.0,
                    world: &world,
                    matrices: &matrices,
                    positions: &positions,
                });
            }
            assert_eq!(batch.len(), 5);
            for (k, frame) in batch.frames().enumerate() {
                let x = ((k as i32 + 1) * 10 + round) as f64;
                assert_eq!(frame.number, k as i64 + 1);
                assert_eq!(frame.time, x / 100.0);
                assert_eq!(frame.world, &[DQuat::from_rotation_z(x), DQuat::IDENTITY]);
                assert_eq!(frame.matrices[0], DMat3::from_quat(frame.world[0]));
                assert_eq!(
                    frame.positions,
                    &[DVec3::new(x, 0.0, 0.0), DVec3::new(0.0, x, 0.0)]
                );
            }
        }
    }
}
