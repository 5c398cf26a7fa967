# An example parameter file: any subset of the keys of description/config/dpra.yaml,
# in SI units (m, rad, kg). Keys not given keep their defaults; --set NAME=VALUE on the
# command line wins over this file. Try: dpra urdf --params examples/params_example.yaml
cp: 0.025          # a longer offset in every offset universal joint
h2: 0.060          # Base-2 60 mm above Platform-1
leg_u_limit: 1.0   # leg universal joints to 57.3 deg
