# A Ray cluster (pip install -e ".[ray]"): python -m sacr2 -m hydra/launcher=ray_cluster +experiment=ablation
# Connects to a running cluster (ray start --head ...; RAY_ADDRESS), one CPU per run.
defaults:
  - ray
ray:
  init:
    address: auto
    # The plugin sets an object store size (meant for a cluster it starts itself) unless one is
    # given, and ray.init refuses any size when it joins a running cluster: null leaves it unset.
    object_store_memory: null
  remote:
    num_cpus: 1
    # A worker or node lost mid-run: Ray runs the job again, into its own folder, where it resumes
    # from its last checkpoint (tests/test_ray_cluster.py). Ray's default, spelled out.
    max_retries: 3
