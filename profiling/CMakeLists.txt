# benchmarks are added by their issues
