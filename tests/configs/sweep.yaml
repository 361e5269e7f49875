# Dry-run test (tests/test_workflow_dag.py): the sweep of issue 4.
# 4 modes x 2 Mach numbers -> 8 pulse jobs, 2 base flows, 2 combined models.
modes: [1, 2, 3, 4]
mach: [0.1, 0.2]
