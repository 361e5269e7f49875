# Conda environment of every rule (snakemake --software-deployment-method conda).
# The flexwing package itself is installed from this checkout (editable). The versions are the
# pins of requirements/constraints.txt (conda-forge names); the pip step installs under them too.
channels:
  - conda-forge
  - nodefaults
dependencies:
  - python=3.11
  - numpy=2.4.6
  - scipy=1.17.1
  - numba=0.68.1
  - python-control=0.10.2
  - slycot=0.7.1
  - xarray=2026.9.0
  - netcdf4=1.7.6
  - matplotlib-base=3.11.2
  - pandas=3.1.2
  - pyyaml=6.0.5
  - jsonschema=4.26.0
  - pip
  - pip:
      - -c ../requirements/constraints.txt
      - -e ../
