# benchmarks are added here
