# Redocly CLI settings for linting openapi.yaml (scripts/lint-openapi.sh). The strict set: every
# finding fails, except for the two rules below.
extends:
  - recommended-strict
rules:
  # The project has not chosen a license, so the spec cannot name one.
  info-license: off
  # Health, readiness, version, the route list, device status and the listings take no body, no
  # parameter and no token: no client error can happen on them, so there is no 4xx to document.
  operation-4xx-response: off
