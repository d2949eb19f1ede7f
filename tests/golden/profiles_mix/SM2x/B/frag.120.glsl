#version 120

void main()
{
    gl_FragData[0] = vec4(0.5, 0.25, 1.0, 1.0);
}

