# Software of every rule: pglsolver itself (installed from this checkout) and its dependencies.
channels:
  - conda-forge
dependencies:
  - python >=3.11
  - numpy >=1.26
  - pyfftw >=0.13
  - xarray >=2024.1
  - netcdf4 >=1.6
  - dask >=2024.1
  - scipy >=1.11
  - matplotlib >=3.8
  - pyyaml >=6
  - jsonschema >=4
  - pip
  - pip:
      - -e ../..
