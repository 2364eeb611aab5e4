//! The assembly cell: products, neighbours, model generators, conveyor, buffer, gripper, human operator.
