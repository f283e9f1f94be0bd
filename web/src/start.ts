// The page's entry: start the worker (./early.ts, a small chunk), then load the notebook
// (./main.ts and everything it imports) as a second chunk, so parsing it overlaps
// Python's start-up instead of delaying it.
import "./early";

void import("./main");
