# DDS types: written next
