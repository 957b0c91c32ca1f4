R
unknown worker: say hello