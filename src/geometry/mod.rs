//! Where the robot is solid (the robot-has-a-body issue): signed distances
//! between segments ([`segment`]), and the robot's and the room's capsules
//! at a door angle ([`scene`]). The checks built on them live in
//! [`crate::limits::clearance`].

pub mod scene;
pub mod segment;

pub use scene::{Body, Capsule, Contact, Obstacle, Scene};
pub use segment::{Point, Segment};
