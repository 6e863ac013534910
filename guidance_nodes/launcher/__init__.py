"""guidance-launch: supervised live graph, bag replay and recording, and the demo."""
