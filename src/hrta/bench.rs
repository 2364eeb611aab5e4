//! Workloads for `cognicell bench hrta`.
