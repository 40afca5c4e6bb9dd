// Placeholder: phantoms are written under issue 2.
