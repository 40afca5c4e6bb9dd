// Placeholder: the devices library is written under issue 5.
