//! The [`Environment`] trait: what an agent controls fills its input link and reads its output link.
