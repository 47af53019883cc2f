"""Classifiers, embeddings and the Latent Space Roadmap."""
