//! The graph-based planner: assembly state graph by disassembly, planning criteria, modified A*Prune.
