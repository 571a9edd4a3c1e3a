env: PointCircle
algo: cpo
iterations: 10
cost_limit: [5]
