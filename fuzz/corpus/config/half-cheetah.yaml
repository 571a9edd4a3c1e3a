env: SafetyHalfCheetahVelocity-v1
seed: 3
cost_noise: estimate
