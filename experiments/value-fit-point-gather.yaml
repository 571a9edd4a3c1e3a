# The critics' fit on the paper's Point-Gather: minibatch Adam (saferl's default) against the CPO
# authors' one trust-region step of a Gaussian regressor (value_fit: trust_region), CPO with the
# paper's PointGather settings, 100 iterations of 50,000 steps.
#   saferl sweep experiments/value-fit-point-gather.yaml --seeds 5 --jobs 1 --set threads=1
name: value-fit-point-gather
env: PointGather
iterations: 100
set: {algo: cpo}
runs:
  adam: {}
  trust-region: {value_fit: trust_region}
