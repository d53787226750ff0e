# The README's headline table: its rows, in order. Each names the table it is read from
# (docs/results/<table>_summary.csv and _aggregate.csv, drawn by python -m sacr2.figures --figure
# <table>) and the variant in it. After redrawing a figure or editing this file:
#   python -m sacr2.figures.headline --write
rows:
  - {label: SAC+Demo, demos: default, table: ablation, variant: SAC+Demo}
  - {label: "+ L_n", demos: default, table: ablation, variant: SAC+Demo +L_n}
  - {label: "+ L_BC", demos: default, table: ablation, variant: SAC+Demo +L_BC}
  - {label: "+ two buffers", demos: default, table: ablation, variant: "SAC+Demo, two buffers"}
  - {label: "+ SACfD's PER", demos: default, table: ablation, variant: "SAC+Demo, SACfD PER"}
  - {label: "+ reset to demos", demos: default, table: ablation, variant: "SAC+Demo, reset to demos"}
  - {label: without pre-training, demos: default, table: ablation, variant: "SAC+Demo, no pre-training"}
  - {label: "+ 10000 pre-training updates on 800 demos", demos: default, table: ablation, variant: "SAC+Demo, 10000 updates on 800 demos"}
  - {label: "SAC+Demo* (+ L_n + L_BC)", demos: default, table: horizon, variant: "SAC+Demo*"}
  - {label: "SAC+Demo*, two buffers", demos: default, table: ablation_star, variant: "SAC+Demo*, two buffers"}
  - {label: "SAC+Demo*, SACfD's PER", demos: default, table: ablation_star, variant: "SAC+Demo*, SACfD PER"}
  - {label: "SAC+Demo*, reset to demos", demos: default, table: ablation_star, variant: "SAC+Demo*, reset to demos"}
  - {label: "SAC+Demo*, 20000 pre-training updates on 2000 demos", demos: default, table: ablation_star, variant: "SAC+Demo*, 20000 updates on 2000 demos"}
  - {label: "SACR2, b = R/(N-1)", demos: default, table: ablation, variant: SACR2}
  - {label: "SACR2, b = R/(N-1), no relabelling", demos: default, table: ablation, variant: SACR2 no relabel}
  - {label: "SACR2*, b = 1", demos: default, table: horizon, variant: "SACR2*, b = 1"}
  - {label: "SACR2*, b = 5", demos: default, table: horizon, variant: "SACR2*, b = 5"}
  - {label: "SACR2*, b = 10", demos: default, table: horizon, variant: "SACR2*, b = 10"}
  - {label: "SACR2*, b = 5, no relabelling", demos: default, table: sota, variant: "SACR2*, b = 5, no relabel"}
  - {label: "SACR2*, b = 10, no relabelling", demos: default, table: sota, variant: "SACR2*, b = 10, no relabel"}
  - {label: "SACR2*, b = 5, N = 9", demos: default, table: horizon, variant: "SACR2*, b = 5, N = 9"}
  - {label: SAC+Demo, demos: fast, table: ablation_fast, variant: SAC+Demo}
  - {label: "+ L_n", demos: fast, table: ablation_fast, variant: SAC+Demo +L_n}
  - {label: "+ L_BC", demos: fast, table: ablation_fast, variant: SAC+Demo +L_BC}
  - {label: "SAC+Demo* (+ L_n + L_BC)", demos: fast, table: horizon, variant: "SAC+Demo*, fast demos"}
  - {label: "SACR2, b = R/(N-1)", demos: fast, table: ablation_fast, variant: SACR2}
  - {label: "SACR2*, b = 1", demos: fast, table: horizon, variant: "SACR2*, b = 1, fast demos"}
  - {label: "SACR2*, b = 5", demos: fast, table: horizon, variant: "SACR2*, b = 5, fast demos"}
  - {label: "SACR2*, b = 10", demos: fast, table: horizon, variant: "SACR2*, b = 10, fast demos"}
  - {label: "SACR2*, b = R/(N-1)", demos: fast, table: horizon, variant: "SACR2*, b = R/(N-1), fast demos"}
  - {label: SAC, demos: none, table: horizon, variant: SAC}
  - {label: "SACR2, N = 13, b = R/(N-1)", demos: none, table: horizon, variant: "SACR2, N = 13, b = R/(N-1)"}
  - {label: "SACR2, N = 9, b = R/(N-1)", demos: none, table: horizon, variant: "SACR2, N = 9, b = R/(N-1)"}
  - {label: "SACR2, N = 9, b = 1", demos: none, table: horizon, variant: "SACR2, N = 9, b = 1"}
  - {label: "extension: SAC+Demo*, value floor", demos: default, table: horizon, variant: "SAC+Demo*, value floor (extension)"}
  - {label: "extension: SAC+Demo*, value floor", demos: fast, table: horizon, variant: "SAC+Demo*, value floor (extension), fast demos"}
  - {label: "intervention: SAC+Demo, Q targets <= 100", demos: default, table: pretrain_ceiling, variant: "SAC+Demo, Q targets <= 100"}
