from setuptools import find_packages, setup

package_name = "drivetrain_description"

setup(
    name=package_name,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + package_name]),
        ("share/" + package_name, ["package.xml"]),
    ],
    install_requires=["setuptools", "PyYAML"],
    zip_safe=True,
    maintainer="drivetrain-twin maintainers",
    maintainer_email="maintainers@drivetrain-twin.dev",
    description="The drivetrain description's file format, shared by the simulator and the detector.",
    license="Apache-2.0",
)
