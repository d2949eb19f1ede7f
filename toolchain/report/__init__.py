"""The validation report: build/report/index.html, report.json, junit.xml."""
