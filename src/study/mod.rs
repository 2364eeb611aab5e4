//! Experiment grids over products, knowledge levels and supply; CSV, plots and reports.
