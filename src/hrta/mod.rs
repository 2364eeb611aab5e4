//! Human-robot task allocation: work descriptions, layouts, the 2-D simulation, fitness and the genetic algorithm.
