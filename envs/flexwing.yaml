# Conda environment of every rule (snakemake --software-deployment-method conda).
# The flexwing package itself is installed from this checkout (editable).
channels:
  - conda-forge
  - nodefaults
dependencies:
  - python=3.11
  - numpy>=1.26
  - scipy>=1.11
  - numba>=0.59
  - python-control>=0.10.1
  - slycot>=0.6
  - xarray>=2024.1
  - netcdf4>=1.6
  - matplotlib-base>=3.8
  - pandas>=2
  - pyyaml>=6
  - jsonschema>=4
  - pip
  - pip:
      - -e ../
